// The operations the CLI and the service share, in one table (in the manner of OSRM's plugins): each takes
// its request document, decodes it into its typed parameters (errors with their JSON pointers), runs the core
// and encodes its answer. A front end picks an operation by name and hands it a Context; it decodes nothing
// itself. `cyclo performance` and POST /v1/performance run the same entry.
//
//   const api::Answer a = api::operation("performance").run(body, {.limits = limits});
//   a.document  // the PerformanceResponse;  a.model_evaluations  // for the service's metrics
#pragma once

#include <atomic>
#include <functional>
#include <string_view>
#include <vector>

#include "cyclo/api/performance.h"
#include "cyclo/api/rig.h"

namespace cyclo::api {

/// What an operation may use besides its request: the limits (and the request's budget), the stored
/// calibrations (the service's; none in the CLI), a progress callback and a cancel flag (sweeps).
struct Context {
  Limits limits;
  CalibrationLookup calibrations;
  std::function<void(double fraction)> progress;
  const std::atomic<bool>* cancel = nullptr;
};

/// How an operation ended: done, or cancelled with the part finished (a sweep's points so far).
enum class Status { kDone, kCancelled };

struct Answer {
  json document;
  Status status = Status::kDone;
  long long model_evaluations = 1;  ///< as the document's statistics report them (one when it reports none)
};

struct Operation {
  const char* name = "";  ///< the CLI's command and the service's metric label
  /// Decodes the request and nothing more (before a job is queued: a bad request is refused at once).
  std::function<void(const json& body, const Limits& limits)> validate;
  std::function<Answer(const json& body, const Context& context)> run;
};

/// performance, sensitivity, optimisation, sweep, reduction, calibration, identification, campaign_simulation,
/// aerofoil_response.
const std::vector<Operation>& operations();
/// The operation of that name; throws std::out_of_range for none.
const Operation& operation(std::string_view name);

}  // namespace cyclo::api
