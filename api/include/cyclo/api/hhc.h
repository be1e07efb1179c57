// The HHC operations' documents: sensitivity matrix, optimisation and amplitude x phase sweeps.
// The CLI (`cyclo sensitivity | optimise | sweep`) and the HTTP service (POST /v1/sensitivity,
// /v1/optimisations, /v1/sweeps) both use exactly these; the contract is api/openapi.yaml.
//
// Each request is a performance request (decode_case) plus one member:
//
//   {"operating_point": {"rpm": 600}, "optimisation": {"method": "ipopt", "harmonics": [3, 5]}}
//
// Angles are degrees in the documents (radians in the core); a sensitivity matrix is per degree.
// Every bad field throws FieldError with its JSON pointer (e.g. /optimisation/harmonics/0).
#pragma once

#include <atomic>
#include <functional>

#include "cyclo/api/performance.h"
#include "cyclo/hhc/optimise.h"
#include "cyclo/hhc/sensitivity.h"
#include "cyclo/hhc/sweep.h"

namespace cyclo::api {

struct SensitivityRequest {
  PerformanceRequest performance;
  hhc::SensitivityOptions options;
};

struct OptimisationRequest {
  PerformanceRequest performance;
  hhc::OptimisationOptions options;
};

struct SweepRequest {
  PerformanceRequest performance;
  hhc::SweepOptions options;
};

SensitivityRequest decode_sensitivity_request(const json& body, const Limits& limits = {});
OptimisationRequest decode_optimisation_request(const json& body, const Limits& limits = {});
SweepRequest decode_sweep_request(const json& body, const Limits& limits = {});

/// POST /v1/sensitivity: rows, columns, matrix (per degree), baseline, statistics.
json run_sensitivity(const json& body, const Limits& limits = {});
/// The SensitivityResponse document of a matrix (run_sensitivity's, or a chunked one's assembly); evaluates the
/// baseline for its "baseline" member under limits' budget.
json encode_sensitivity_result(const SensitivityRequest& req, const rotor::RotorModel& model,
                               const hhc::SensitivitySummary& s, const Limits& limits);

/// POST /v1/optimisations: method, status, message, inputs, baseline, optimised, reduction, ...
json run_optimisation(const json& body, const Limits& limits = {});

/// POST /v1/sweeps (an asynchronous job over HTTP; its result is the SweepResult schema).
/// Validates the whole request before any work starts (FieldError), then runs the grid on
/// limits.sweep_threads threads. `progress` (may be empty) receives non-decreasing fractions in
/// [0, 1], never concurrently, possibly from a worker thread. When *cancel becomes true the sweep
/// stops at the next point and the result has "status": "cancelled" with the finished points.
json run_sweep(const json& body, const Limits& limits, const std::function<void(double fraction)>& progress,
               const std::atomic<bool>* cancel);
/// The SweepResult document of a sweep's summary (run_sweep's, or a chunked sweep's assembly); evaluates the
/// baseline for its "baseline" member under limits' budget.
json encode_sweep_result(const SweepRequest& req, const rotor::RotorModel& model, const hhc::SweepSummary& s,
                         const Limits& limits);

}  // namespace cyclo::api
