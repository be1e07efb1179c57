#include "cyclo/api/simulation.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>

#include "cyclo/api/harmonics.h"
#include "cyclo/api/issues.h"

namespace cyclo::api {
namespace {

using rotor::kDegPerRad;
using rotor::kRadPerDeg;

// A number or an array of `size` numbers, each in `range` (absent: empty).
Eigen::VectorXd number_or_array(Reader& r, const char* member, std::size_t size, Range range, const std::string& what) {
  if (!r.has(member)) return {};
  const json* v = r.raw(member);
  const std::string ptr = r.pointer_of(member);
  if (v->is_number()) return Eigen::VectorXd::Constant(1, Reader::check_number(*v, ptr, range));
  if (!v->is_array())
    throw FieldError(code::kWrongType, ptr, "a number or an array of " + std::to_string(size) + " numbers (" + what + ")",
                     v->type_name());
  if (v->size() != size)
    throw FieldError(code::kOutOfRange, ptr, "an array of " + std::to_string(size) + " numbers (" + what + ")",
                     std::to_string(v->size()) + " items");
  Eigen::VectorXd out(static_cast<Eigen::Index>(size));
  for (std::size_t i = 0; i < size; ++i)
    out[static_cast<Eigen::Index>(i)] = Reader::check_number((*v)[i], pointer_index(ptr, i), range);
  return out;
}

std::vector<double> deg_list(Reader& r, const char* member, std::size_t harmonics, double top) {
  const Eigen::VectorXd v = number_or_array(r, member, harmonics, {.max = top},
                                            "degrees, one per harmonic");
  std::vector<double> out;
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v[i] * kRadPerDeg);
  return out;
}

int output_count(const rotor::PerformanceCase& c) { return 4 * c.model.vibration_harmonic_count; }

}  // namespace

void decode_controller_settings(Reader o, hhc::ControllerOptions& c, const rotor::PerformanceCase& plant,
                                const Limits& limits, const std::vector<int>* harmonics) {
  const std::size_t nz = static_cast<std::size_t>(output_count(plant));
  const std::string id = o.string("identification", "rls", {"fixed", "batch", "rls", "kalman"});
  c.identification = id == "fixed"   ? hhc::Identification::kFixed
                     : id == "batch" ? hhc::Identification::kBatch
                     : id == "rls"   ? hhc::Identification::kRls
                                     : hhc::Identification::kKalman;
  c.update = o.string("update", "deterministic", {"deterministic", "cautious"}) == "deterministic"
                 ? hhc::Update::kDeterministic
                 : hhc::Update::kCautious;
  const int top = std::min(limits.max_harmonic, (plant.model.steps_per_revolution - 1) / 2);
  if (harmonics) {
    if (o.has("harmonics"))
      throw FieldError(code::kConflict, o.pointer_of("harmonics"), "no harmonics (the campaign's are used)",
                       brief(*o.raw("harmonics"), 64));
    c.harmonics = *harmonics;
  } else {
    c.harmonics = decode_harmonic_list(o, "harmonics",
                                       {.fallback = c.harmonics,
                                        .max_items = static_cast<std::size_t>(limits.max_optimisation_harmonics),
                                        .top = top,
                                        .core_checks = true});
  }
  const std::size_t nh = c.harmonics.size();
  if (auto a = deg_list(o, "max_amplitude_deg", nh, limits.max_hhc_amplitude_deg); !a.empty()) c.max_amplitude_rad = a;
  c.max_step_rad = deg_list(o, "max_step_deg", nh, limits.max_hhc_amplitude_deg);
  if (o.has("reference_z")) c.reference_z = number_or_array(o, "reference_z", nz, {}, "one per z entry");
  if (c.reference_z.size() == 1) c.reference_z = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(nz), c.reference_z[0]);
  c.output_weights = number_or_array(o, "output_weights", nz, {.max = 1e12}, "one per z entry");
  if (c.output_weights.size() == 1)
    c.output_weights = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(nz), c.output_weights[0]);
  // Input and step weights per deg^2 in the document (u in degrees), per rad^2 in the core.
  const double per_rad2 = kDegPerRad * kDegPerRad;
  c.input_weights = number_or_array(o, "input_weight_per_deg2", 2 * nh, {.max = 1e6},
                                    "one per input, sine then cosine per harmonic") * per_rad2;
  c.step_weights = number_or_array(o, "step_weight_per_deg2", 2 * nh, {.max = 1e6},
                                   "one per input, sine then cosine per harmonic") * per_rad2;
  if (o.has("measurement_sd"))
    c.measurement_sd = number_or_array(o, "measurement_sd", nz, {.max = 1},
                                       "z units, one per z entry");
  // The contract's own upper limits here; signs, open intervals and the iteration minimums are
  // ControllerOptions::validate's (the caller maps its issue at the member's pointer, in degrees).
  c.start_matrix_sd_fraction = o.number("start_matrix_sd_fraction", c.start_matrix_sd_fraction, {.max = 100});
  c.forgetting_factor = o.number("forgetting_factor", c.forgetting_factor);
  c.process_sd_matrix_fraction = o.number("process_sd_matrix_fraction", c.process_sd_matrix_fraction, {.max = 10});
  c.process_sd_z0_fraction = o.number("process_sd_z0_fraction", c.process_sd_z0_fraction, {.max = 10});
  c.target_reduction_j = o.number("target_reduction_j", c.target_reduction_j);
  c.stall_iterations = o.integer("stall_iterations", c.stall_iterations, {.max = kMaxSimulationIterations});
  c.stall_tolerance = o.number("stall_tolerance", c.stall_tolerance);
  c.divergence_factor = o.number("divergence_factor", c.divergence_factor, {.max = 1e6});
  c.max_iterations = o.integer("max_iterations", c.max_iterations, {.max = kMaxSimulationIterations});
  c.rank_tolerance = o.number("rank_tolerance", c.rank_tolerance);
  const bool forgetting_given = o.has("forgetting_factor");
  const bool process_given = o.has("process_sd_matrix_fraction") || o.has("process_sd_z0_fraction");
  o.finish();
  if (forgetting_given && c.identification != hhc::Identification::kRls)
    throw FieldError(code::kConflict, o.pointer_of("forgetting_factor"), "forgetting_factor only with identification \"rls\"",
                     "identification \"" + id + "\"");
  if (process_given && c.identification != hhc::Identification::kKalman)
    throw FieldError(code::kConflict,
                     o.pointer_of(o.has("process_sd_matrix_fraction") ? "process_sd_matrix_fraction" : "process_sd_z0_fraction"),
                     "process noise only with identification \"kalman\"", "identification \"" + id + "\"");
}

namespace {

void decode_rig(Reader r, hhc::RigOptions& rig, const rotor::PerformanceCase& plant) {
  const std::size_t nz = static_cast<std::size_t>(output_count(plant));
  rig.measurement_sd = number_or_array(r, "measurement_sd", nz, {.max = 1}, "z units, one per z entry");
  rig.cam_error_sd_rad = r.number("cam_error_deg", 0.0, {.max = 5}) * kRadPerDeg;
  if (r.has("gains")) {
    const std::string ptr = r.pointer_of("gains");
    const json& a = r.array("gains", nz / 2);
    if (a.size() != nz / 2)
      throw FieldError(code::kOutOfRange, ptr,
                       "an array of " + std::to_string(nz / 2) + " gains (one per sine-cosine pair of z)",
                       std::to_string(a.size()) + " items");
    rig.gains.resize(static_cast<Eigen::Index>(nz / 2));
    for (std::size_t j = 0; j < a.size(); ++j) {
      Reader g(a[j], pointer_index(ptr, j));
      const double m = g.number("magnitude", 1.0, {.min = 0, .max = 100, .min_exclusive = true});
      const double ph = g.number("phase_deg", 0.0, {.min = -360, .max = 360});
      g.finish();
      rig.gains[static_cast<Eigen::Index>(j)] = std::polar(m, ph * kRadPerDeg);
    }
  }
  const std::string scheme = r.string("matrix_scheme", "exact", {"exact", "central"});
  rig.matrix_scheme = scheme == "exact" ? hhc::Scheme::kExact : hhc::Scheme::kCentral;
  r.finish();
}

// u as inputs at the controller's harmonics (sine then cosine per harmonic, as hhc::RotorResponse::inputs).
json inputs_doc(const std::vector<int>& harmonics, const Eigen::VectorXd& u) {
  json a = json::array();
  if (u.size() == 0) return a;
  for (std::size_t k = 0; k < harmonics.size(); ++k)
    a.push_back(encode_hhc_input({harmonics[k], u[2 * k], u[2 * k + 1]}));
  return a;
}

json or_null(int cams) { return cams < 0 ? json(nullptr) : json(cams); }
json or_null(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

json levels_doc(const std::array<int, 3>& v) {
  return {{"50", or_null(v[0])}, {"90", or_null(v[1])}, {"99", or_null(v[2])}};
}

json campaign_doc(const hhc::CampaignSimulation& s, const std::vector<int>& harmonics) {
  json runs = json::array();
  for (const auto& r : s.runs) {
    runs.push_back({{"kind", hhc::to_string(r.kind)},
                    {"inputs", inputs_doc(harmonics, r.u_commanded)},
                    {"applied_inputs", inputs_doc(harmonics, r.u_applied)},
                    {"j_measured", r.j_measured},
                    {"v_measured", r.v_measured},
                    {"j_true", r.j_true},
                    {"v_true", r.v_true},
                    {"predicted_j", r.kind == hhc::RunKind::kControl ? json(r.predicted_j) : json(nullptr)},
                    {"predicted_j_sd", r.kind == hhc::RunKind::kControl ? json(r.predicted_j_sd) : json(nullptr)},
                    {"matrix_error", or_null(r.matrix_error)},
                    {"z_measured", std::vector<double>(r.z_measured.data(), r.z_measured.data() + r.z_measured.size())},
                    {"thrust_n", r.thrust_n},
                    {"power_w", r.power_w},
                    {"power_loading_n_per_w", r.power_loading_n_per_w},
                    {"converged", r.converged}});
  }
  return {{"status", hhc::to_string(s.status)},
          {"message", s.message},
          {"runs", runs},
          {"totals",
           {{"cams", s.cams},
            {"perturbation_cams", s.perturbation_cams},
            {"control_iterations", s.control_iterations},
            {"cams_to_v_reduction", levels_doc(s.cams_to_v_reduction)},
            {"reduction_v_final", s.reduction_v_final},
            {"reduction_j_final", s.reduction_j_final},
            {"power_loading_change", s.power_loading_change},
            {"start_matrix_error", or_null(s.start_matrix_error)}}},
          {"statistics",
           {{"model_evaluations", s.plant_work.solves + s.controller_work.solves},
            {"plant_evaluations", s.plant_work.solves},
            {"controller_model_evaluations", s.controller_work.solves}}}};
}

json monte_carlo_doc(const hhc::MonteCarloSummary& m) {
  json outcomes = json::object();
  for (int i = 0; i < static_cast<int>(m.outcomes.size()); ++i)
    if (m.outcomes[i]) outcomes[hhc::to_string(static_cast<hhc::LoopStatus>(i))] = m.outcomes[i];
  return {{"seeds", m.seeds},
          {"finished", m.finished},
          {"reached", levels_doc(m.reached)},
          {"median_cams", levels_doc(m.median_cams)},
          {"p90_cams", levels_doc(m.p90_cams)},
          {"median_cams_printed", m.median_cams_printed},
          {"median_reduction_v_final", m.median_reduction_v_final},
          {"median_power_loading_change", m.median_power_loading_change},
          {"outcomes", outcomes},
          {"definition",
           "cams after the baseline until the true V is first down by 50, 90 and 99 %; median and 90th percentile "
           "by nearest rank over all seeds, a campaign that never got there counting as infinitely many (null "
           "when that rank falls on one)"}};
}

}  // namespace

namespace {

// The Monte Carlo over the request's seeds from the `first`-th on (threads: the limits' sweep threads).
hhc::MonteCarloOptions monte_carlo_options(const SimulationRequest& req, const Limits& limits, long first) {
  hhc::MonteCarloOptions mc;
  mc.seeds = static_cast<int>(req.seeds - first);
  mc.first_seed = req.options.seed + static_cast<unsigned long long>(first);
  mc.threads = std::max(1, limits.sweep_threads);
  return mc;
}

}  // namespace

SimulationRequest decode_simulation_request(const json& body, const Limits& limits) {
  Reader root(body);
  SimulationRequest req;
  // The plant: a performance request. The controller model: the plant's document with the members given
  // changed (a merge patch), so it differs from the plant only where it says so.
  const json* plant_doc = root.raw("plant");
  const json plant_body = plant_doc ? *plant_doc : json::object();
  {
    Reader p(plant_body, "/plant");
    req.plant = decode_case(p, limits);
    p.finish();
  }
  json controller_body = plant_body;
  if (const json* patch = root.raw("controller_model")) {
    if (!patch->is_object())
      throw FieldError(code::kWrongType, "/controller_model", "an object (members that differ from the plant's)",
                       patch->type_name());
    controller_body.merge_patch(*patch);
  }
  {
    Reader c(controller_body, "/controller_model");
    req.controller_model = decode_case(c, limits);
    c.finish();
  }
  // A simulated campaign runs the plant hundreds of times and takes the controller model's exact matrix: the
  // vortex model (~10 s an evaluation, no exact derivatives) is refused here rather than failing inside.
  for (const auto& [which, rc] : {std::pair{"/plant", &req.plant.rotor_case}, {"/controller_model", &req.controller_model.rotor_case}}) {
    if (rc->model.aerodynamics == "vortex")
      throw FieldError(code::kInvalidValue, std::string(which) + "/model/aerodynamics",
                       "a model with exact derivatives and millisecond evaluations (a simulated campaign needs both)",
                       "\"vortex\"");
  }
  const auto& pc = req.plant.rotor_case;
  if (output_count(req.controller_model.rotor_case) != output_count(pc) ||
      req.controller_model.rotor_case.rotor.blade_count != pc.rotor.blade_count)
    throw FieldError(code::kConflict, "/controller_model",
                     "a controller model with the plant's z (blade count and vibration harmonics)",
                     "blade count " + std::to_string(req.controller_model.rotor_case.rotor.blade_count) + ", " +
                         std::to_string(req.controller_model.rotor_case.model.vibration_harmonic_count) +
                         " vibration harmonics");

  auto& o = req.options;
  decode_rig(root.object("rig"), o.rig, pc);
  decode_controller_settings(root.object("controller"), o.controller, pc, limits, nullptr);
  // The controller is told the rig's noise unless it is given its own (a noise-free rig: 1e-6, a floor, since
  // the estimators' covariances scale with it).
  if (!root.has("controller") || !Reader(*root.raw("controller"), "/controller").has("measurement_sd")) {
    const auto& sd = o.rig.measurement_sd;
    o.controller.measurement_sd = sd.size() ? Eigen::VectorXd(sd.cwiseMax(1e-6)) : Eigen::VectorXd::Constant(1, 1e-6);
  }
  {
    Reader s = root.object("start");
    o.start = s.string("strategy", "model_matrix", {"model_matrix", "perturbations"}) == "model_matrix"
                  ? hhc::Start::kModelMatrix
                  : hhc::Start::kPerturbations;
    o.perturbation_amplitude_rad =
        s.number("perturbation_deg", o.perturbation_amplitude_rad * kDegPerRad,
                 {.max = limits.max_hhc_amplitude_deg}) * kRadPerDeg;
    o.perturbation_both_signs = s.boolean("both_signs", o.perturbation_both_signs);
    if (o.start == hhc::Start::kModelMatrix && (s.has("perturbation_deg") || s.has("both_signs")))
      throw FieldError(code::kConflict, s.pointer_of(s.has("perturbation_deg") ? "perturbation_deg" : "both_signs"),
                       "perturbation settings only with strategy \"perturbations\"", "strategy \"model_matrix\"");
    s.finish();
  }
  {
    Reader s = root.object("seeds");
    o.seed = static_cast<unsigned long long>(s.integer("first", 1, {.min = 0, .max = 2147483647}));
    req.seeds = s.integer("count", 1, {.max = kMaxSimulationSeeds});
    s.finish();
  }
  root.finish();
  require_valid(o.validate(output_count(pc)), "", body);
  // The contract's own limit on the seeds above; at least one is MonteCarloOptions::validate's.
  require_valid(monte_carlo_options(req, limits, 0).validate(), "", Renames{{"seeds", {"seeds", "count"}}});
  return req;
}

SimulationResult run_simulation(const SimulationRequest& req, const Limits& limits,
                                const std::function<void(double)>& progress, const std::atomic<bool>* cancel) {
  const rotor::RotorModel plant_model(req.plant.rotor_case), controller_model(req.controller_model.rotor_case);
  const std::vector<int>& hs = req.options.controller.harmonics;
  const hhc::RotorResponse plant(plant_model, hs, {.warm_start = true, .pitch_extrema = false, .budget = limits.budget});
  const hhc::RotorResponse controller(controller_model, hs,
                                      {.warm_start = true, .pitch_extrema = false, .budget = limits.budget});
  // Progress: the Monte Carlo seeds first (when more than one), then the reported campaign of the first seed.
  const double share = req.seeds > 1 ? static_cast<double>(req.seeds) / (req.seeds + 1) : 0.0;
  const auto part = [&](double from, double width) -> std::function<void(double)> {
    if (!progress) return {};
    return [&progress, from, width](double f) { progress(from + width * std::clamp(f, 0.0, 1.0)); };
  };
  SimulationResult r;
  r.request = req;
  r.force_reference_n = plant_model.force_reference_n();
  r.labels = plant_model.vibration_labels();
  if (req.seeds > 1) {
    const hhc::MonteCarloOptions mc = monte_carlo_options(req, limits, 0);
    r.monte_carlo = hhc::monte_carlo_campaigns(plant, controller, req.options, mc, part(0, share), cancel);
    r.cancelled = r.monte_carlo->cancelled;
  }
  if (!r.cancelled) {
    r.campaign = hhc::simulate_campaign(plant, controller, req.options, part(share, 1 - share), cancel);
    r.cancelled = r.campaign->status == hhc::LoopStatus::kCancelled;
  }
  if (progress && !r.cancelled) progress(1.0);
  return r;
}

json encode_simulation(const SimulationResult& r) {
  json out;
  out["units"] = {{"z", "force coefficient (MODEL 8)"}, {"force_reference_n", r.force_reference_n}};
  out["labels"] = r.labels;
  long long evaluations = 0;
  if (r.monte_carlo) out["monte_carlo"] = monte_carlo_doc(*r.monte_carlo);
  if (r.campaign) {
    const hhc::CampaignSimulation& s = *r.campaign;
    out["campaign"] = campaign_doc(s, r.request.options.controller.harmonics);
    out["campaign"]["seed"] = r.request.options.seed;
    evaluations = s.plant_work.solves + s.controller_work.solves;
  }
  out["status"] = r.cancelled ? "cancelled" : "done";
  out["statistics"] = {{"model_evaluations", std::max<long long>(1, evaluations)}};
  require_finite(out);
  return out;
}

// ---- in chunks (api/chunked.h): the seeds in chunks of kSimulationChunkSeeds, then the reported campaign ----

long simulation_chunk_count(const json& body, const Limits& limits) {
  const SimulationRequest req = decode_simulation_request(body, limits);
  if (req.seeds <= 1) return 1;
  return (req.seeds + kSimulationChunkSeeds - 1) / kSimulationChunkSeeds + 1;
}

json run_simulation_chunk(const json& body, long index, const Limits& limits, const std::function<void(double)>& progress,
                          const std::atomic<bool>* cancel) {
  const SimulationRequest req = decode_simulation_request(body, limits);
  const long n = simulation_chunk_count(body, limits);
  if (index < 0 || index >= n)
    throw std::invalid_argument("campaign simulation chunk " + std::to_string(index) + " of " + std::to_string(n));
  const rotor::RotorModel plant_model(req.plant.rotor_case), controller_model(req.controller_model.rotor_case);
  const std::vector<int>& hs = req.options.controller.harmonics;
  const hhc::RotorResponse plant(plant_model, hs, {.warm_start = true, .pitch_extrema = false, .budget = limits.budget});
  const hhc::RotorResponse controller(controller_model, hs,
                                      {.warm_start = true, .pitch_extrema = false, .budget = limits.budget});
  if (index == n - 1) {  // the reported campaign of the first seed
    const hhc::CampaignSimulation s = hhc::simulate_campaign(plant, controller, req.options, progress, cancel);
    json c = campaign_doc(s, hs);
    c["seed"] = req.options.seed;
    return {{"campaign", c},
            {"cancelled", s.status == hhc::LoopStatus::kCancelled},
            {"evaluations", s.plant_work.solves + s.controller_work.solves}};
  }
  const long first = index * kSimulationChunkSeeds;
  hhc::MonteCarloOptions mc = monte_carlo_options(req, limits, first);
  mc.seeds = static_cast<int>(std::min<long>(kSimulationChunkSeeds, req.seeds - first));
  const std::vector<hhc::MonteCarloSeed> seeds = hhc::monte_carlo_seeds(plant, controller, req.options, mc, progress, cancel);
  json list = json::array();
  for (const auto& r : seeds) {
    if (!r.done) {
      list.push_back(nullptr);
      continue;
    }
    list.push_back({static_cast<int>(r.status), r.cams[0], r.cams[1], r.cams[2], r.printed, or_null(r.reduction_v),
                    or_null(r.pl_change)});
  }
  return {{"first", first}, {"seeds", list}};
}

json assemble_simulation(const json& body, const std::vector<json>& chunks, bool cancelled, const Limits& limits) {
  const SimulationRequest req = decode_simulation_request(body, limits);
  const long n = simulation_chunk_count(body, limits);
  if (static_cast<long>(chunks.size()) != n)
    throw std::invalid_argument("a campaign simulation of " + std::to_string(req.seeds) + " seeds has " +
                                std::to_string(n) + " chunks, not " + std::to_string(chunks.size()));
  const rotor::RotorModel plant_model(req.plant.rotor_case);
  json out;
  out["units"] = {{"z", "force coefficient (MODEL 8)"}, {"force_reference_n", plant_model.force_reference_n()}};
  out["labels"] = plant_model.vibration_labels();
  bool stopped = false;
  const auto number = [](const json& v) { return v.is_null() ? std::nan("") : v.get<double>(); };
  if (req.seeds > 1) {
    std::vector<hhc::MonteCarloSeed> seeds(req.seeds);
    for (long i = 0; i + 1 < n; ++i) {
      const json& c = chunks[i];
      if (c.is_null()) {
        if (!cancelled) throw std::invalid_argument("campaign simulation chunk " + std::to_string(i) + " has no result");
        continue;
      }
      const long first = c.at("first").get<long>();
      if (first != i * kSimulationChunkSeeds)
        throw std::invalid_argument("campaign simulation chunk " + std::to_string(i) + " starts at seed " + std::to_string(first));
      const json& list = c.at("seeds");
      for (std::size_t k = 0; k < list.size(); ++k) {
        if (list[k].is_null() || first + static_cast<long>(k) >= req.seeds) continue;
        const json& r = list[k];
        seeds[first + k] = {true, static_cast<hhc::LoopStatus>(r.at(0).get<int>()),
                            {r.at(1).get<int>(), r.at(2).get<int>(), r.at(3).get<int>()},
                            r.at(4).get<int>(), number(r.at(5)), number(r.at(6))};
      }
    }
    const hhc::MonteCarloSummary m = hhc::summarise_monte_carlo(seeds, true);
    if (!cancelled && m.finished != req.seeds)
      throw std::invalid_argument("the campaign simulation's chunks leave " + std::to_string(req.seeds - m.finished) +
                                  " seeds out");
    out["monte_carlo"] = monte_carlo_doc(m);
    stopped = m.cancelled;
  }
  long long evaluations = 0;
  const json& last = chunks.back();
  if (!stopped && !last.is_null()) {
    out["campaign"] = last.at("campaign");
    stopped = last.at("cancelled").get<bool>();
    evaluations = last.at("evaluations").get<long long>();
  } else if (!cancelled) {
    throw std::invalid_argument("the campaign simulation's reported campaign has no result");
  } else {
    stopped = true;
  }
  out["status"] = stopped ? "cancelled" : "done";
  out["statistics"] = {{"model_evaluations", std::max<long long>(1, evaluations)}};
  require_finite(out);
  return out;
}

json run_simulation(const json& body, const Limits& limits, const std::function<void(double)>& progress,
                    const std::atomic<bool>* cancel) {
  return encode_simulation(run_simulation(decode_simulation_request(body, limits), limits, progress, cancel));
}

}  // namespace cyclo::api
