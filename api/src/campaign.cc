#include "cyclo/api/campaign.h"

#include <algorithm>

#include "cyclo/api/harmonics.h"
#include "cyclo/rig/identification.h"
#include "cyclo/rotor/inertial_loads.h"

#include <cmath>

namespace cyclo::api {

const char* to_string(RunKind kind) {
  switch (kind) {
    case RunKind::kBaseline: return "baseline";
    case RunKind::kPerturbation: return "perturbation";
    case RunKind::kOptimum: return "optimum";
    case RunKind::kOther: return "other";
  }
  return "other";
}

std::optional<RunKind> run_kind(std::string_view name) {
  for (RunKind k : {RunKind::kBaseline, RunKind::kPerturbation, RunKind::kOptimum, RunKind::kOther})
    if (name == to_string(k)) return k;
  return std::nullopt;
}

void check_campaign_case(const json& c, const std::string& pointer, const Limits& limits) {
  if (!c.is_object()) throw FieldError(code::kWrongType, pointer, "the case {operating_point, rotor, air, model}", brief(c, 64));
  if (c.contains("hhc"))
    throw FieldError(code::kUnknownField, pointer_child(pointer, "hhc"), "no hhc in the case (each run states its own)", "hhc");
  Reader r(c, pointer);
  (void)decode_case(r, limits);
  r.finish();
}

CampaignRequest decode_campaign_request(const json& body, const Limits& limits,
                                        const std::function<bool(const std::string&)>& exists) {
  CampaignRequest out;
  Reader root(body);
  if (!root.has("name")) throw FieldError(code::kMissingField, "/name", "the campaign's name", "absent");
  out.name = root.string("name", "");
  if (out.name.empty() || out.name.size() > 200)
    throw FieldError(code::kOutOfRange, "/name", "1 to 200 characters", std::to_string(out.name.size()) + " characters");
  const json* c = root.raw("case");
  if (!c) throw FieldError(code::kMissingField, "/case", "the case {operating_point, rotor, air, model}", "absent");
  check_campaign_case(*c, "/case", limits);
  out.case_request = *c;
  out.harmonics = read_campaign_harmonics(root, "harmonics", limits);
  if (root.has("calibration")) {
    out.calibration = root.string("calibration", "");
    if (!valid_calibration_name(*out.calibration) || !exists(*out.calibration))
      throw FieldError(code::kInvalidValue, "/calibration", "the name of a stored calibration (GET /v1/calibrations lists them)",
                       brief(json(*out.calibration)));
  }
  root.finish();
  return out;
}

json read_campaign_harmonics(Reader& root, const char* member, const Limits& limits) {
  return json(decode_harmonic_list(
      root, member, {.fallback = {3}, .max_items = 8, .top = limits.max_harmonic, .empty_is_fallback = true}));
}

json hhc_components(const json& resolved) {
  json out = json::array();
  for (const auto& h : resolved)
    out.push_back({{"harmonic", h.at("harmonic")}, {"sine_deg", h.at("sine_deg")}, {"cosine_deg", h.at("cosine_deg")}});
  return out;
}

json decode_case_hhc(const json& request, const Limits& limits) {
  json body = request;
  if (body.is_object()) body.erase("cam");
  json out = json::array();
  for (const auto& h : decode_performance_request(body, limits).rotor_case.harmonics) out.push_back(encode_hhc_input(h));
  return out;
}

json case_with(const json& case_request, const json& hhc) {
  json body = case_request;
  body["hhc"] = hhc;
  return body;
}

json campaign_model(const json& case_request, const json& hhc_resolved, const Limits& limits) {
  return run_performance(case_with(case_request, hhc_components(hhc_resolved)), limits).at("vibration");
}

namespace {

/// The model at a run's inputs: what the run's response shows beside the measurement, and what its record
/// is checked against.
struct ModelAtRun {
  json vibration;
  double thrust_n = 0;
  double rpm = 0;
};

ModelAtRun model_at_run(const PerformanceRequest& perf, const Limits& limits) {
  const rotor::RotorModel model(perf.rotor_case);
  charge(limits);
  const json out = encode_performance(model.evaluate(), perf);
  require_finite(out);
  return {out.at("vibration"), out.at("mean").at("thrust_n").get<double>(), perf.rotor_case.rpm};
}

}  // namespace

void check_record_speed(const json& reduction, double case_rpm, const std::string& pointer) {
  const double measured = reduction.at("speed").at("rpm_mean").get<double>();
  const double ratio = measured / case_rpm;
  if (std::abs(ratio - 1.0) <= kRecordSpeedTolerance) return;
  std::string cause;
  // A record whose times are in seconds but labelled ms (or the reverse) runs 1000 times too fast (slow).
  if (std::abs(std::log10(ratio) - 3.0) < 0.3)
    cause = "the record's time unit: times in seconds labelled \"ms\" read 1000 times too fast; state \"units\": {\"time\": \"s\"}";
  else if (std::abs(std::log10(ratio) + 3.0) < 0.3)
    cause = "the record's time unit: times in milliseconds labelled \"s\" read 1000 times too slow; state \"units\": {\"time\": \"ms\"}";
  else
    cause = "the record's time unit, its once-per-revolution pulse (more than one pulse a revolution, or missed pulses), or a "
            "record from another campaign";
  throw FieldError(code::kInvalidValue, pointer,
                   "a measured speed within " + format_number(100 * kRecordSpeedTolerance) + " % of the campaign's " +
                       format_number(case_rpm) + " rpm",
                   format_number(measured) + " rpm (" + format_number(ratio) + " times the campaign's)",
                   "the record's measured speed is " + format_number(measured) + " rpm, the campaign runs at " +
                       format_number(case_rpm) + " rpm; likely cause: " + cause);
}

json record_thrust_warnings(const json& reduction, double model_thrust_n) {
  json out = json::array();
  const double measured = reduction.at("mean").at("thrust_n").get<double>();
  if (!(model_thrust_n > 0)) return out;
  const double ratio = measured / model_thrust_n;
  if (ratio >= 1.0 / kRecordThrustFactor && ratio <= kRecordThrustFactor) return out;
  out.push_back({{"code", "implausible_force"},
                 {"pointer", "/reduction/record/units/force"},
                 {"message", "the record's mean thrust is " + format_number(measured) + " N, " + format_number(ratio) +
                                 " times the model's " + format_number(model_thrust_n) + " N at these inputs (plausible: " +
                                 format_number(1.0 / kRecordThrustFactor) + " to " + format_number(kRecordThrustFactor) +
                                 " times); check the force unit, the balance's zero (tare) and the channel wiring"},
                 {"measured_thrust_n", measured},
                 {"model_thrust_n", model_thrust_n}});
  return out;
}

CampaignRun read_campaign_run(const json& case_request, const json& body, const Limits& limits,
                              const CalibrationLookup& lookup, const json& default_calibration, const std::string& base) {
  CampaignRun run;
  Reader root(body, base);
  if (!root.has("kind")) throw FieldError(code::kMissingField, root.pointer_of("kind"), "baseline, perturbation, optimum or other", "absent");
  run.kind = *run_kind(root.string("kind", "", {"baseline", "perturbation", "optimum", "other"}));
  // The inputs, read as the case's performance request would read them (pointers <base>/hhc/...).
  const json* hhc = root.raw("hhc");
  run.hhc = json::array();
  const PerformanceRequest perf = [&] {
    const json merged = case_with(case_request, hhc ? *hhc : json::array());
    Reader r(merged, base);
    PerformanceRequest p = decode_case(r, limits);
    r.finish();
    return p;
  }();
  for (const auto& h : perf.rotor_case.harmonics) run.hhc.push_back(encode_hhc_input(h));
  if (root.has("cam_id")) run.cam_id = root.string("cam_id", "");
  const bool has_v = root.has("vibration"), has_r = root.has("reduction");
  if (has_v && has_r) throw FieldError(code::kConflict, root.pointer_of("reduction"), "either vibration or reduction", "both");
  if (!has_v && !has_r)
    throw FieldError(code::kMissingField, root.pointer_of("vibration"), "the measured vibration {z} or a reduction request", "absent");
  std::optional<Reader> vib;
  json reduction_request;
  if (has_v) {
    vib.emplace(root.object("vibration"));
  } else {
    const json* r = root.raw("reduction");
    if (!r->is_object()) throw FieldError(code::kWrongType, root.pointer_of("reduction"), "a reduction request object", brief(*r, 64));
    reduction_request = *r;
    // The record was measured on the campaign's rotor, in its air, and is corrected with its calibration,
    // unless the request says otherwise.
    for (const char* k : {"rotor", "air"})
      if (!reduction_request.contains(k) && case_request.contains(k)) reduction_request[k] = case_request[k];
    if (!reduction_request.contains("calibration") && !default_calibration.is_null())
      reduction_request["calibration"] = default_calibration;
  }
  const ModelAtRun model = model_at_run(perf, limits);
  run.model = model.vibration;
  const json& labels = run.model.at("labels");
  const std::size_t n = labels.size();
  if (vib) {
    const std::string zp = vib->pointer_of("z");
    if (!vib->has("z")) throw FieldError(code::kMissingField, zp, "the measured vibration vector z", "absent");
    const json& z = vib->array("z", 64);
    if (z.size() != n)
      throw FieldError(code::kOutOfRange, zp,
                       std::to_string(n) + " entries (" + labels.front().get<std::string>() + " .. " + labels.back().get<std::string>() + ")",
                       std::to_string(z.size()) + " entries");
    json zz = json::array();
    double j = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double x = Reader::check_number(z[i], pointer_index(zp, i), {});
      zz.push_back(x);
      j += x * x;
    }
    if (const json* l = vib->raw("labels"); l && *l != labels)
      throw FieldError(code::kInvalidValue, vib->pointer_of("labels"), labels.dump(), brief(*l, 200));
    vib->optional_number("j");
    vib->optional_number("v");
    const std::string source = vib->string("source", "posted");
    vib->finish();
    run.vibration = {{"labels", labels}, {"z", zz}, {"j", j}, {"v", std::sqrt(j)}, {"source", source}};
  }
  root.finish();
  run.warnings = json::array();
  if (!vib) {
    const std::string reduction_ptr = root.pointer_of("reduction");
    run.reduction = run_reduction(reduction_request, limits, lookup, reduction_ptr);
    // Plausibility against the campaign (README: record plausibility): the speed refuses, the force warns.
    check_record_speed(run.reduction, model.rpm, reduction_ptr + "/record/units/time");
    run.warnings = record_thrust_warnings(run.reduction, model.thrust_n);
    run.vibration = run.reduction.at("vibration");
    if (run.vibration.at("labels") != labels)
      throw FieldError(code::kInvalidValue, reduction_ptr + "/reduction/vibration_harmonics", "the model's vibration labels " + labels.dump(),
                       run.vibration.at("labels").dump());
  }
  return run;
}

json identify_campaign(const json& case_request, const json& harmonics, const std::vector<CampaignRunRef>& runs,
                       const json& reference_z, const Limits& limits) {
  std::vector<std::size_t> baselines, perturbations;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (runs[i].kind == RunKind::kBaseline) baselines.push_back(i);
    if (runs[i].kind == RunKind::kPerturbation) perturbations.push_back(i);
  }
  if (baselines.empty())
    throw FieldError(code::kMissingField, "/runs", "exactly one run of kind baseline", "none among " + std::to_string(runs.size()) + " runs",
                     "the campaign has no baseline run; add one (kind baseline) before identifying");
  if (baselines.size() > 1) {
    std::string ids;
    for (std::size_t i : baselines) ids += (ids.empty() ? "" : ", ") + runs[i].id;
    throw FieldError(code::kConflict, pointer_index("/runs", baselines[1]), "exactly one run of kind baseline",
                     std::to_string(baselines.size()) + " baselines",
                     "the campaign has " + std::to_string(baselines.size()) + " baseline runs (" + ids + "); identification needs exactly one");
  }
  const CampaignRunRef& base = runs[baselines[0]];
  for (const auto& h : base.hhc) {
    for (const auto& n : harmonics)
      if (h.at("harmonic") == n && h.at("amplitude_deg").get<double>() > 0)
        throw FieldError(code::kInvalidValue, pointer_index("/runs", baselines[0]) + "/hhc",
                         "a baseline without inputs at the identified harmonics " + harmonics.dump(), h.dump(),
                         "the baseline run " + base.id + " has an input at an identified harmonic; perturbations are measured from u = 0");
  }
  // The identification's parameters straight from the stored runs, each read with its pointer in the
  // campaign (/runs/i), so that an error names the run as the campaign document lists it.
  IdentificationRequest req;
  req.performance = decode_performance_request(case_request, limits);
  for (const auto& n : harmonics) req.harmonics.push_back(n.get<int>());
  const auto labels = rotor::RotorModel(req.performance.rotor_case).vibration_labels();
  req.baseline_z = read_baseline_z(Reader(json{{"z", base.z}}, pointer_index("/runs", baselines[0])), labels);
  for (std::size_t i : perturbations)
    req.runs.push_back(read_identification_run(
        Reader(json{{"hhc", hhc_components(runs[i].hhc)}, {"z", runs[i].z}}, pointer_index("/runs", i)), req.harmonics, labels));
  {
    const json params = reference_z.is_null() ? json::object() : json{{"reference_z", reference_z}};
    Reader r(params);
    req.reference_z = read_reference_z(r, labels);
  }
  const json result = identify(req, limits, "/runs");
  json perturbation_ids = json::array();
  for (std::size_t i : perturbations) perturbation_ids.push_back(runs[i].id);
  return {{"baseline_run", base.id}, {"perturbation_runs", perturbation_ids}, {"identification", result}};
}

json single_step_cam_request(const json& case_request, const json& identification, const json& cam_options) {
  json request = case_with(case_request, hhc_components(identification.at("single_step").at("inputs")));
  request["cam"] = cam_options.is_null() ? json::object() : cam_options;
  return request;
}

IdentificationParams decode_identification_params(Reader& root) {
  IdentificationParams p;
  p.order_cam = root.boolean("order_cam", false);
  const json* cam = root.raw("cam");
  if (cam && !p.order_cam) throw FieldError(code::kConflict, "/cam", "cam options only with \"order_cam\": true", "order_cam false");
  if (cam && !cam->is_object()) throw FieldError(code::kWrongType, "/cam", "an object of cam options", brief(*cam, 64));
  if (cam) p.cam_options = *cam;
  if (const json* z = root.raw("reference_z")) p.reference_z = *z;
  p.identified_mass_moment = root.string("mass_moment", "case", {"case", "identified"}) == "identified";
  return p;
}

IdentificationParams decode_identification_params(const json& body) {
  Reader root(body);
  const IdentificationParams p = decode_identification_params(root);
  root.finish();
  return p;
}

json identify_mass_moment(const json& case_request, const std::vector<CampaignRunRef>& runs, const Limits& limits) {
  PerformanceRequest perf = decode_performance_request(case_request, limits);
  perf.rotor_case.model.hub_loads = rotor::HubLoads::kAerodynamic;
  const rotor::RotorModel model(perf.rotor_case);
  const auto labels = model.vibration_labels();
  std::vector<rig::MassMomentRun> fit_runs;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::string ptr = pointer_index("/runs", i);
    Eigen::VectorXd z = read_baseline_z(Reader(json{{"z", runs[i].z}}, ptr), labels);
    // The run's inputs read as the case reads them (as campaign_model does).
    const std::vector<rotor::HarmonicInput> inputs =
        decode_performance_request(case_with(case_request, hhc_components(runs[i].hhc)), limits).rotor_case.harmonics;
    charge(limits);
    const auto aero = model.evaluate(inputs).vibration.z;
    const auto unit = rotor::inertial_vibration_per_mass_moment(model, inputs);
    fit_runs.push_back({std::move(z), Eigen::Map<const Eigen::VectorXd>(aero.data(), Eigen::Index(aero.size())),
                        Eigen::Map<const Eigen::VectorXd>(unit.data(), Eigen::Index(unit.size()))});
  }
  // One blade's response per unit m x_g is of order omega^2 (N per kg m), omega^2 / force_ref in C_T units.
  const double w = perf.rotor_case.omega_rad_s();
  const rig::MassMomentFit f = [&] {
    try {
      return rig::fit_mass_moment(fit_runs, w * w / model.force_reference_n());
    } catch (const std::invalid_argument& e) {
      throw FieldError(code::kInfeasible, "/runs", "runs that determine the blade's mass moment m x_g", e.what(), e.what());
    }
  }();
  json per_run = json::array();
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const Eigen::VectorXd mz = fit_runs[i].aerodynamic + f.estimate_kg_m * fit_runs[i].unit;
    per_run.push_back({{"run", runs[i].id},
                       {"residual_norm", f.residual_norm(Eigen::Index(i))},
                       {"model_z", std::vector<double>(mz.data(), mz.data() + mz.size())}});
  }
  const double case_mxg = perf.rotor_case.rotor.blade_mass().mass_moment_kg_m();
  json out = {{"status", "identified"},
              {"estimate_kg_m", f.estimate_kg_m},
              {"sd_kg_m", f.sd_kg_m},
              {"ci95_kg_m", f.ci95_kg_m},
              {"dof", f.dof},
              {"entries", f.entries},
              {"residual_rms", f.residual_rms},
              {"case_kg_m", case_mxg},
              {"runs", per_run}};
  require_finite(out);
  return out;
}

json case_with_mass_moment(const json& case_request, double mass_moment_kg_m, const std::string& pointer, const Limits& limits) {
  const rotor::RotorGeometry g = decode_performance_request(case_request, limits).rotor_case.rotor;
  if (!(g.blade_mass_kg > 0))
    throw FieldError(code::kInfeasible, pointer, "a case with a blade mass (rotor.blade_mass_kg > 0)",
                     format_number(g.blade_mass_kg) + " kg",
                     "the identified mass moment m x_g = " + format_number(mass_moment_kg_m) +
                         " kg m needs the blade's mass to place its centre of gravity; state rotor.blade_mass_kg");
  const double xg = mass_moment_kg_m / g.blade_mass_kg;
  json c = case_request;
  json& rotor = c["rotor"];
  if (!rotor.is_object()) rotor = json::object();
  rotor["blade_mass_kg"] = g.blade_mass_kg;
  rotor["cg_behind_pitch_axis_m"] = xg;
  rotor["pitch_inertia_kg_m2"] = std::max(g.pitch_inertia_kg_m2, g.blade_mass_kg * xg * xg);
  json& model = c["model"];
  if (!model.is_object()) model = json::object();
  model["hub_loads"] = "total";
  // The case with the identified blade is the service's, not the client's: a fault in it is the mass moment's.
  try {
    decode_performance_request(c, limits);
  } catch (const FieldError& e) {
    throw FieldError(e.code, pointer, e.expected, e.got,
                     "the case with the identified mass moment is invalid at " + e.pointer + ": " +
                         (e.detail.empty() ? std::string(e.what()) : e.detail));
  }
  return c;
}

MassMomentStep campaign_mass_moment(const json& case_request, const std::vector<CampaignRunRef>& runs,
                                    const IdentificationParams& params, const Limits& limits) {
  MassMomentStep step{nullptr, case_request};
  try {
    step.report = identify_mass_moment(case_request, runs, limits);
  } catch (const FieldError& e) {
    if (params.identified_mass_moment || e.code != code::kInfeasible) throw;
    step.report = {{"status", "undetermined"}, {"reason", e.detail.empty() ? std::string(e.what()) : e.detail}};
  }
  step.report["model"] = params.identified_mass_moment ? "identified" : "case";
  if (params.identified_mass_moment) {
    step.model_case = case_with_mass_moment(case_request, step.report.at("estimate_kg_m").get<double>(), "/mass_moment", limits);
    const json& r = step.model_case.at("rotor");
    step.report["model_case"] = {{"blade_mass_kg", r.at("blade_mass_kg")},
                                 {"cg_behind_pitch_axis_m", r.at("cg_behind_pitch_axis_m")},
                                 {"pitch_inertia_kg_m2", r.at("pitch_inertia_kg_m2")},
                                 {"hub_loads", "total"}};
  }
  return step;
}

json mass_moment_record(const json& report, const std::vector<CampaignRunRef>& runs, const std::string& identified_at) {
  json out = json::object();
  for (const char* k : {"status", "reason", "estimate_kg_m", "sd_kg_m", "ci95_kg_m", "dof", "entries", "residual_rms", "case_kg_m",
                        "model"})
    if (report.contains(k)) out[k] = report.at(k);
  json ids = json::array();
  for (const auto& r : runs) ids.push_back(r.id);
  out["runs"] = ids;
  if (!identified_at.empty()) out["identified_at"] = identified_at;
  return out;
}

json mass_moment_now(const json& record, const std::vector<std::string>& run_ids) {
  if (record.is_null()) return nullptr;
  const json& used = record.at("runs");
  std::vector<std::string> then;
  for (const auto& id : used) then.push_back(id.get<std::string>());
  if (then == run_ids) return record;
  std::size_t added = 0, deleted = 0;
  for (const auto& id : run_ids) added += std::find(then.begin(), then.end(), id) == then.end();
  for (const auto& id : then) deleted += std::find(run_ids.begin(), run_ids.end(), id) == run_ids.end();
  return {{"status", "stale"},
          {"reason", "the campaign's runs changed since the identification (" + std::to_string(added) + " added, " +
                         std::to_string(deleted) + " deleted): identify again for the mass moment of these runs"},
          {"identified", record}};
}

json run_campaign_identification(const json& case_request_as_given, const json& harmonics, const std::vector<CampaignRunRef>& runs,
                                 const IdentificationParams& params, const Limits& limits, const CamCutter& cut) {
  // The model side of every comparison: the case as given, or with the identified mass moment.
  MassMomentStep mm = campaign_mass_moment(case_request_as_given, runs, params, limits);
  const json& case_request = mm.model_case;
  json out = identify_campaign(case_request, harmonics, runs, params.reference_z, limits);
  out["mass_moment"] = std::move(mm.report);
  if (!params.order_cam) return out;
  const json& inputs = out["identification"].at("single_step").at("inputs");
  const json request = single_step_cam_request(case_request, out["identification"], params.cam_options);
  try {
    out["cam"] = cut(request);
  } catch (const CamCheckFailed&) {
    throw;
  } catch (const FieldError& e) {
    if (e.pointer.rfind("/hhc", 0) != 0) throw;
    throw FieldError(code::kInfeasible, "/order_cam", "single-step inputs a cam can carry", brief(inputs, 200),
                     std::string("the single step's inputs cannot be cut: ") + e.what());
  }
  return out;
}

namespace {

// A cam set's request: {harmonic, amplitudes_deg, cam?} plus what `extra` reads; `input(n, A)` makes the
// hhc entries of one amplitude, each with its component label.
template <class Extra, class Input>
std::vector<CamSetItem> cam_set(const json& case_request, const json& harmonics, const json& body, const Limits& limits,
                                Extra&& extra, Input&& input) {
  Reader root(body);
  if (!root.has("harmonic")) throw FieldError(code::kMissingField, "/harmonic", "one of the campaign's harmonics " + harmonics.dump(), "absent");
  const int n = root.integer("harmonic", 0, {.min = 1, .max = double(limits.max_harmonic)});
  bool known = false;
  for (const auto& h : harmonics) known = known || h.get<int>() == n;
  if (!known) throw FieldError(code::kInvalidValue, "/harmonic", "one of the campaign's harmonics " + harmonics.dump(), std::to_string(n));
  extra(root);
  if (!root.has("amplitudes_deg")) throw FieldError(code::kMissingField, "/amplitudes_deg", "1 to 8 amplitudes in degrees", "absent");
  const json& a = root.array("amplitudes_deg", 8);
  if (a.empty()) throw FieldError(code::kOutOfRange, "/amplitudes_deg", "1 to 8 amplitudes in degrees", "[]");
  std::vector<double> amplitudes;
  for (std::size_t i = 0; i < a.size(); ++i)
    amplitudes.push_back(Reader::check_number(a[i], pointer_index("/amplitudes_deg", i),
                                              {.min = 0, .max = limits.max_hhc_amplitude_deg, .min_exclusive = true}));
  const json* cam = root.raw("cam");
  if (cam && !cam->is_object()) throw FieldError(code::kWrongType, "/cam", "an object of cam options", brief(*cam, 64));
  root.finish();
  std::vector<CamSetItem> out;
  for (double amp : amplitudes) {
    for (auto& [component, h] : input(n, amp)) {
      CamSetItem item{component, amp, json(), case_with(case_request, json::array({h}))};
      const PerformanceRequest perf = decode_performance_request(item.cam_request, limits);
      item.hhc = json::array({encode_hhc_input(perf.rotor_case.harmonics.front())});
      item.cam_request["cam"] = cam ? *cam : json::object();
      out.push_back(std::move(item));
    }
  }
  return out;
}

}  // namespace

std::vector<CamSetItem> perturbation_cam_requests(const json& case_request, const json& harmonics, const json& body,
                                                  const Limits& limits) {
  return cam_set(case_request, harmonics, body, limits, [](Reader&) {}, [](int n, double amp) {
    return std::vector<std::pair<std::string, json>>{
        {"sine", {{"harmonic", n}, {"sine_deg", amp}, {"cosine_deg", 0.0}}},
        {"cosine", {{"harmonic", n}, {"sine_deg", 0.0}, {"cosine_deg", amp}}}};
  });
}

std::vector<CamSetItem> confirmation_cam_requests(const json& case_request, const json& harmonics, const json& body,
                                                  const Limits& limits) {
  double phase_deg = 0;
  return cam_set(
      case_request, harmonics, body, limits,
      [&](Reader& root) {
        if (!root.has("phase_deg"))
          throw FieldError(code::kMissingField, "/phase_deg", "the optimum's phase in degrees (the single step's phase_deg)", "absent");
        phase_deg = root.number("phase_deg", 0.0, {.min = -3600, .max = 3600});
      },
      [&](int n, double amp) {
        return std::vector<std::pair<std::string, json>>{
            {"", {{"harmonic", n}, {"amplitude_deg", amp}, {"phase_deg", phase_deg}}}};
      });
}

}  // namespace cyclo::api
