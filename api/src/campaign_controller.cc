#include "cyclo/api/campaign_controller.h"

#include <cmath>
#include <stdexcept>

#include "cyclo/api/issues.h"
#include "cyclo/hhc/response.h"
#include "cyclo/hhc/sensitivity.h"

namespace cyclo::api {
namespace {

using rotor::kDegPerRad;
using rotor::kRadPerDeg;

std::vector<int> harmonic_vector(const json& harmonics) {
  std::vector<int> out;
  for (const auto& h : harmonics) out.push_back(h.get<int>());
  return out;
}

json vector_doc(const Eigen::VectorXd& v, double scale = 1.0) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i] * scale);
  return a;
}

json matrix_doc(const Eigen::MatrixXd& m, double scale) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) rows.push_back(vector_doc(m.row(i).transpose(), scale));
  return rows;
}

// The resolved inputs of u (rad, sine then cosine per harmonic).
json inputs_doc(const std::vector<int>& hs, const Eigen::VectorXd& u) {
  json a = json::array();
  for (std::size_t k = 0; k < hs.size(); ++k) {
    const Eigen::Index i = static_cast<Eigen::Index>(2 * k);
    a.push_back(encode_hhc_input({hs[k], u[i], u[i + 1]}));
  }
  return a;
}

// u of a run's resolved inputs at the campaign's harmonics; inputs at another harmonic are refused (the
// controller's model has no column for them).
Eigen::VectorXd run_inputs(const json& hhc, const std::vector<int>& hs, const std::string& pointer) {
  Eigen::VectorXd u = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(2 * hs.size()));
  for (std::size_t j = 0; j < hhc.size(); ++j) {
    const int n = hhc[j].at("harmonic").get<int>();
    std::size_t k = 0;
    while (k < hs.size() && hs[k] != n) ++k;
    if (k == hs.size())
      throw FieldError(code::kInvalidValue, pointer_index(pointer, j) + "/harmonic",
                       "an input at one of the campaign's harmonics (the controller's inputs)", std::to_string(n));
    u[static_cast<Eigen::Index>(2 * k)] += hhc[j].at("sine_deg").get<double>() * kRadPerDeg;
    u[static_cast<Eigen::Index>(2 * k + 1)] += hhc[j].at("cosine_deg").get<double>() * kRadPerDeg;
  }
  return u;
}

}  // namespace

CampaignControllerSettings decode_campaign_controller(const json& settings, const json& case_request,
                                                      const json& harmonics, const Limits& limits,
                                                      const std::string& base) {
  const PerformanceRequest perf = decode_performance_request(case_request, limits);
  const std::vector<int> hs = harmonic_vector(harmonics);
  CampaignControllerSettings s;
  Reader root(settings, base);
  s.start = root.string("start", "model_matrix", {"model_matrix", "perturbations"}) == "model_matrix"
                ? hhc::Start::kModelMatrix
                : hhc::Start::kPerturbations;
  // The controller members are the settings' own (one object): read them from a copy without "start".
  json rest = settings;
  rest.erase("start");
  decode_controller_settings(Reader(rest, base), s.options, perf.rotor_case, limits, &hs);
  require_valid(s.options.validate(4 * perf.rotor_case.model.vibration_harmonic_count), base, settings);
  return s;
}

json run_campaign_controller(const json& case_request_as_given, const json& harmonics, const json& settings,
                             const std::vector<CampaignRunRef>& runs, const IdentificationParams& params,
                             const Limits& limits, const CamCutter& cut) {
  // The model side (the start matrix, the cam): the case as given, or with the identified mass moment.
  MassMomentStep mm = campaign_mass_moment(case_request_as_given, runs, params, limits);
  const json& case_request = mm.model_case;
  CampaignControllerSettings s = decode_campaign_controller(settings, case_request, harmonics, limits, "/controller");
  const PerformanceRequest perf = decode_performance_request(case_request, limits);
  const std::vector<int>& hs = s.options.harmonics;
  const int nz = 4 * perf.rotor_case.model.vibration_harmonic_count;
  if (!params.reference_z.is_null()) {
    const json& r = params.reference_z;
    if (!r.is_array() || static_cast<int>(r.size()) != nz)
      throw FieldError(code::kOutOfRange, "/reference_z", "an array of " + std::to_string(nz) + " numbers (one per z entry)",
                       brief(r, 64));
    s.options.reference_z.resize(nz);
    for (int i = 0; i < nz; ++i)
      s.options.reference_z[i] = Reader::check_number(r[static_cast<std::size_t>(i)], pointer_index("/reference_z", i), {});
  }

  // Exactly one baseline, without inputs at the campaign's harmonics.
  int baseline = -1;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    if (runs[k].kind != RunKind::kBaseline) continue;
    if (baseline >= 0)
      throw FieldError(code::kConflict, pointer_index("/runs", k) + "/kind", "exactly one baseline run",
                       "a second baseline (the first is /runs/" + std::to_string(baseline) + ")");
    baseline = static_cast<int>(k);
  }
  if (baseline < 0)
    throw FieldError(code::kMissingField, "/runs", "a baseline run (u = 0) before the controller can start",
                     std::to_string(runs.size()) + " runs, none a baseline");
  const auto z_of = [&](std::size_t k) {
    const json& z = runs[k].z;
    Eigen::VectorXd v(static_cast<Eigen::Index>(z.size()));
    for (std::size_t i = 0; i < z.size(); ++i) v[static_cast<Eigen::Index>(i)] = z[i].get<double>();
    return v;
  };
  const std::size_t b = static_cast<std::size_t>(baseline);
  if (run_inputs(runs[b].hhc, hs, pointer_index("/runs", b) + "/hhc").norm() != 0.0)
    throw FieldError(code::kInvalidValue, pointer_index("/runs", b) + "/hhc",
                     "a baseline without inputs at the campaign's harmonics (u = 0)", brief(runs[b].hhc, 120));

  // The start matrix: the model's exact dz/du at u = 0 (per rad), or none (perturbation runs first).
  Eigen::MatrixXd start;
  if (s.start == hhc::Start::kModelMatrix) {
    const rotor::RotorModel model(perf.rotor_case);
    const hhc::RotorResponse response(model, hs, {.warm_start = true, .pitch_extrema = false, .budget = limits.budget});
    hhc::SensitivityOptions so;
    so.harmonics = hs;
    so.scheme = hhc::Scheme::kExact;
    start = hhc::compute_sensitivity(response, so).matrix;
  }
  hhc::Controller c(s.options, z_of(b), start);
  int used = 1;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    if (k == b) continue;
    const std::string ptr = pointer_index("/runs", k);
    const Eigen::VectorXd u = run_inputs(runs[k].hhc, hs, ptr + "/hhc");
    const hhc::RunKind kind = runs[k].kind == RunKind::kPerturbation ? hhc::RunKind::kPerturbation : hhc::RunKind::kControl;
    try {
      c.add_run(u, z_of(k), kind);
    } catch (const std::invalid_argument& e) {
      throw FieldError(code::kInvalidValue, ptr, "a run the controller can take", e.what(), e.what());
    }
    ++used;
  }

  const hhc::ControllerStep step = c.next_input();
  const hhc::ControllerEstimate est = c.estimate();
  json next = {{"status", hhc::to_string(step.status)}, {"message", step.message}};
  if (step.usable()) {
    next["inputs"] = inputs_doc(hs, step.u);
    next["predicted_z"] = vector_doc(step.predicted_z);
    next["predicted_z_sd"] = vector_doc(step.predicted_z_sd);
    next["predicted_j"] = step.predicted_j;
    next["predicted_j_sd"] = step.predicted_j_sd;
    next["predicted_v"] = std::sqrt(std::max(0.0, step.predicted_j));
    next["amplitude_limited"] = step.amplitude_limited;
    next["step_limited"] = step.step_limited;
  }
  json estimate = {{"identified", est.identified}, {"columns", hhc::input_labels(hs)}, {"units", "per_deg"}};
  if (est.identified) {
    estimate["matrix"] = matrix_doc(est.t, kRadPerDeg);
    estimate["matrix_sd"] = matrix_doc(est.t_sd, kRadPerDeg);
    estimate["z0"] = vector_doc(est.z0);
    estimate["z0_sd"] = vector_doc(est.z0_sd);
  }
  json measured_j = json::array();
  for (double j : c.measured_j()) measured_j.push_back(j);
  json out;
  out["controller"] = {{"identification", hhc::to_string(s.options.identification)},
                       {"update", hhc::to_string(s.options.update)},
                       {"start", hhc::to_string(s.start)},
                       {"status", hhc::to_string(c.status())},
                       {"baseline_run", runs[b].id},
                       {"runs_used", used},
                       {"control_runs", c.control_runs()},
                       {"measured_j", measured_j},
                       {"estimate", estimate},
                       {"next", next}};
  out["mass_moment"] = std::move(mm.report);
  require_finite(out);
  if (params.order_cam) {
    if (!step.usable())
      throw FieldError(code::kInfeasible, "/order_cam", "a next input the controller can propose",
                       std::string(hhc::to_string(step.status)) + ": " + step.message);
    json request = case_with(case_request, hhc_components(next["inputs"]));
    request["cam"] = params.cam_options.is_null() ? json::object() : params.cam_options;
    try {
      out["cam"] = cut(request);
    } catch (const CamCheckFailed&) {
      throw;
    } catch (const FieldError& e) {
      if (e.pointer.rfind("/hhc", 0) != 0) throw;
      throw FieldError(code::kInfeasible, "/order_cam", "next inputs a cam can carry", brief(next["inputs"], 200),
                       std::string("the controller's next inputs cannot be cut: ") + e.what());
    }
  }
  return out;
}

}  // namespace cyclo::api
