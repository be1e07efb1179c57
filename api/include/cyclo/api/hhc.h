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
#include <list>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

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

/// Finite-difference sensitivity matrices of models without exact derivatives (the vortex model, ~10 s an
/// evaluation), kept in this process: by the case as given (PerformanceRequest::case_key), the harmonics,
/// the scheme used and the perturbation. The sensitivity operation and the single-step optimisation both
/// read and fill it. Bounded (kCapacity entries, the least recently used dropped); thread-safe.
class SensitivityCache {
 public:
  static constexpr std::size_t kCapacity = 16;
  struct Entry {
    hhc::SensitivitySummary summary;    ///< the matrix and the response at u = 0
    rotor::PerformanceResult baseline;  ///< the baseline as the performance operation reports it
  };
  static SensitivityCache& instance();
  /// The key of a matrix: the case, the harmonics, the scheme (after the fallback) and the perturbation.
  static std::string key(const PerformanceRequest& p, const std::vector<int>& harmonics, hhc::Scheme scheme,
                         double perturbation_rad);
  /// A short, stable digest of a key (FNV-1a 64, hexadecimal), reported in the results.
  static std::string digest(const std::string& key);
  std::shared_ptr<const Entry> find(const std::string& key);
  void put(const std::string& key, Entry entry);
  void clear();
  std::size_t size();

 private:
  std::mutex mu_;
  std::list<std::pair<std::string, std::shared_ptr<const Entry>>> entries_;  ///< most recently used first
};

/// Model evaluations an operation is expected to take (the service's up-front work estimate, and the
/// progress of a vortex-model job): the baseline, every difference column, the re-runs it reports; fewer when
/// SensitivityCache holds its matrix (a vortex sensitivity 0, a single step 2).
long expected_evaluations(const SensitivityRequest& request);
long expected_evaluations(const OptimisationRequest& request);

// The typed steps (api/operations.h): run on decoded parameters, then encode the result.
struct SensitivityResult {
  SensitivityRequest request;
  hhc::SensitivitySummary summary;
  rotor::PerformanceResult baseline;
  std::optional<bool> cached;  ///< set for a model without exact derivatives: whether the cache had the matrix
  std::string cache_key;       ///< its digest (SensitivityCache::digest)
};
/// `progress` (may be empty): per revolution of a marched model (MarchWatch) over expected_evaluations.
SensitivityResult run_sensitivity(const SensitivityRequest& request, const Limits& limits,
                                  const std::function<void(double fraction)>& progress = {});
json encode_sensitivity(const SensitivityResult& result);

struct OptimisationResult {
  OptimisationRequest request;
  hhc::OptimisationSummary summary;
  std::vector<rotor::HarmonicInput> inputs;     ///< the optimised inputs
  rotor::PerformanceResult baseline, optimised;  ///< cold re-runs, as the performance operation reports them
  std::optional<bool> cached;  ///< a single step on a model without exact derivatives: matrix from the cache
  std::string cache_key;
};
OptimisationResult run_optimisation(const OptimisationRequest& request, const Limits& limits,
                                    const std::function<void(double fraction)>& progress = {});
json encode_optimisation(const OptimisationResult& result);

struct SweepResult {
  SweepRequest request;
  hhc::SweepSummary summary;
  rotor::PerformanceResult baseline;
};
SweepResult run_sweep(const SweepRequest& request, const Limits& limits,
                      const std::function<void(double fraction)>& progress, const std::atomic<bool>* cancel);
json encode_sweep(const SweepResult& result);

// The three steps at once (decode, run, encode).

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
