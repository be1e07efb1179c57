// The operations the CLI and the service share, in one table (in the manner of OSRM's plugins). Each is
// three typed steps:
//
//   decode(json, context)    -> its parameters (every bad field a FieldError with its JSON pointer), from the
//                               context's limits (and a reduction's stored calibrations)
//   run(parameters, context) -> its typed result (the core's answer)
//   encode(result)           -> its document
//
// A front end picks an operation by name and hands it a Context; it decodes nothing itself. `cyclo performance`
// and POST /v1/performance run the same entry, through the same three steps.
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

/// One operation's three steps, typed.
template <class Params, class Result>
struct Steps {
  std::function<Params(const json& body, const Context& context)> decode;
  std::function<Result(const Params& params, const Context& context)> run;
  std::function<json(const Result& result)> encode;
};

/// An operation as the front ends see it: its steps composed.
struct Operation {
  const char* name = "";  ///< the CLI's command and the service's metric label
  /// decode() and nothing more (before a job is queued: a bad request is refused at once).
  std::function<void(const json& body, const Limits& limits)> validate;
  /// encode(run(decode(body))).
  std::function<Answer(const json& body, const Context& context)> run;
};

/// The answer of an encoded document (its status and model evaluations read from it).
Answer answer_of(json document);

template <class Params, class Result>
Operation make_operation(const char* name, Steps<Params, Result> steps) {
  Operation op;
  op.name = name;
  op.validate = [decode = steps.decode](const json& body, const Limits& limits) {
    (void)decode(body, Context{.limits = limits});
  };
  op.run = [steps](const json& body, const Context& context) {
    return answer_of(steps.encode(steps.run(steps.decode(body, context), context)));
  };
  return op;
}

/// performance, sensitivity, optimisation, sweep, reduction, calibration, identification, campaign_simulation,
/// aerofoil_response.
const std::vector<Operation>& operations();
/// The operation of that name; throws std::out_of_range for none.
const Operation& operation(std::string_view name);

}  // namespace cyclo::api
