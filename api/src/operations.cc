#include "cyclo/api/operations.h"

#include <stdexcept>
#include <string>

#include "cyclo/api/aerofoil_response.h"
#include "cyclo/api/hhc.h"
#include "cyclo/api/rig.h"
#include "cyclo/api/simulation.h"

namespace cyclo::api {
namespace {

long long evaluations_of(const json& document) {
  if (document.contains("statistics") && document["statistics"].contains("model_evaluations") &&
      document["statistics"]["model_evaluations"].is_number())
    return document["statistics"]["model_evaluations"].get<long long>();
  return 1;
}

}  // namespace

Answer answer_of(json document) {
  Answer a;
  a.model_evaluations = evaluations_of(document);
  if (document.contains("status") && document["status"] == "cancelled") a.status = Status::kCancelled;
  a.document = std::move(document);
  return a;
}

const std::vector<Operation>& operations() {
  static const std::vector<Operation> list = {
      make_operation<PerformanceRequest, PerformanceAnswer>(
          "performance", {[](const json& b, const Context& c) { return decode_performance_request(b, c.limits); },
                          [](const PerformanceRequest& p, const Context& c) { return run_performance(p, c.limits, c.progress); },
                          encode_performance_answer}),
      make_operation<SensitivityRequest, SensitivityResult>(
          "sensitivity", {[](const json& b, const Context& c) { return decode_sensitivity_request(b, c.limits); },
                          [](const SensitivityRequest& p, const Context& c) { return run_sensitivity(p, c.limits, c.progress); },
                          encode_sensitivity}),
      make_operation<OptimisationRequest, OptimisationResult>(
          "optimisation", {[](const json& b, const Context& c) { return decode_optimisation_request(b, c.limits); },
                           [](const OptimisationRequest& p, const Context& c) { return run_optimisation(p, c.limits, c.progress); },
                           encode_optimisation}),
      make_operation<SweepRequest, SweepResult>(
          "sweep", {[](const json& b, const Context& c) { return decode_sweep_request(b, c.limits); },
                    [](const SweepRequest& p, const Context& c) { return run_sweep(p, c.limits, c.progress, c.cancel); },
                    encode_sweep}),
      make_operation<ReductionRequest, ReductionResult>(
          "reduction",
          {[](const json& b, const Context& c) { return decode_reduction_request(b, c.limits, c.calibrations); },
           [](const ReductionRequest& p, const Context&) { return run_reduction(p); }, encode_reduction_result}),
      make_operation<CalibrationRequest, CalibrationRequest>(
          "calibration", {[](const json& b, const Context& c) { return decode_calibration_request(b, c.limits); },
                          [](const CalibrationRequest& p, const Context&) { return p; }, encode_calibration}),
      make_operation<IdentificationRequest, IdentificationResult>(
          "identification",
          {[](const json& b, const Context& c) { return decode_identification_request(b, c.limits); },
           [](const IdentificationRequest& p, const Context& c) { return run_identification(p, c.limits); },
           encode_identification}),
      make_operation<SimulationRequest, SimulationResult>(
          "campaign_simulation",
          {[](const json& b, const Context& c) { return decode_simulation_request(b, c.limits); },
           [](const SimulationRequest& p, const Context& c) { return run_simulation(p, c.limits, c.progress, c.cancel); },
           encode_simulation}),
      make_operation<AerofoilResponseRequest, AerofoilResponseResult>(
          "aerofoil_response",
          {[](const json& b, const Context& c) { return decode_aerofoil_response_request(b, c.limits); },
           [](const AerofoilResponseRequest& p, const Context& c) { return run_aerofoil_response(p, c.limits); },
           encode_aerofoil_response}),
  };
  return list;
}

const Operation& operation(std::string_view name) {
  for (const auto& op : operations())
    if (name == op.name) return op;
  throw std::out_of_range("no operation " + std::string(name));
}

}  // namespace cyclo::api
