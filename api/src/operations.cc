#include "cyclo/api/operations.h"

#include <stdexcept>
#include <string>

#include "cyclo/api/aerofoil_response.h"
#include "cyclo/api/hhc.h"
#include "cyclo/api/simulation.h"

namespace cyclo::api {
namespace {

long long evaluations_of(const json& document) {
  if (document.contains("statistics") && document["statistics"].contains("model_evaluations") &&
      document["statistics"]["model_evaluations"].is_number())
    return document["statistics"]["model_evaluations"].get<long long>();
  return 1;
}

Answer answer(json document) {
  Answer a;
  a.model_evaluations = evaluations_of(document);
  if (document.contains("status") && document["status"] == "cancelled") a.status = Status::kCancelled;
  a.document = std::move(document);
  return a;
}

}  // namespace

const std::vector<Operation>& operations() {
  static const std::vector<Operation> list = {
      {"performance", [](const json& b, const Limits& l) { (void)decode_performance_request(b, l); },
       [](const json& b, const Context& c) { return answer(run_performance(b, c.limits)); }},
      {"sensitivity", [](const json& b, const Limits& l) { (void)decode_sensitivity_request(b, l); },
       [](const json& b, const Context& c) { return answer(run_sensitivity(b, c.limits)); }},
      {"optimisation", [](const json& b, const Limits& l) { (void)decode_optimisation_request(b, l); },
       [](const json& b, const Context& c) { return answer(run_optimisation(b, c.limits)); }},
      {"sweep", [](const json& b, const Limits& l) { (void)decode_sweep_request(b, l); },
       [](const json& b, const Context& c) { return answer(run_sweep(b, c.limits, c.progress, c.cancel)); }},
      {"reduction", {}, [](const json& b, const Context& c) { return answer(run_reduction(b, c.limits, c.calibrations)); }},
      {"calibration", {}, [](const json& b, const Context& c) { return answer(run_calibration(b, c.limits)); }},
      {"identification", {}, [](const json& b, const Context& c) { return answer(run_identification(b, c.limits)); }},
      {"campaign_simulation", [](const json& b, const Limits& l) { (void)decode_simulation_request(b, l); },
       [](const json& b, const Context& c) { return answer(run_simulation(b, c.limits, c.progress, c.cancel)); }},
      {"aerofoil_response", [](const json& b, const Limits& l) { validate_aerofoil_response(b, l); },
       [](const json& b, const Context& c) { return answer(run_aerofoil_response(b, c.limits)); }},
  };
  return list;
}

const Operation& operation(std::string_view name) {
  for (const auto& op : operations())
    if (name == op.name) return op;
  throw std::out_of_range("no operation " + std::string(name));
}

}  // namespace cyclo::api
