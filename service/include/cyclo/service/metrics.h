// Prometheus text exposition (format 0.0.4) of the service's counters.
//
//   cyclo_http_requests_total{route,method,status}        counter
//   cyclo_http_request_duration_seconds{route}            histogram
//   cyclo_model_evaluations_total{operation}              counter: operations run through the model
//   cyclo_jobs{state}                                     gauge (from the store)
//   cyclo_compute_slots_busy, cyclo_compute_queue_depth   gauges
//   cyclo_cams_stored                                     gauge
#pragma once

#include <array>
#include <map>
#include <mutex>
#include <string>
#include <tuple>

namespace cyclo::service {

class Metrics {
 public:
  static constexpr std::array<double, 14> kBuckets = {0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1,
                                                      0.25,  0.5,    1.0,   2.5,  5.0,   10.0, 30.0};

  void observe_request(const std::string& route, const std::string& method, int status, double seconds);
  void count_evaluations(const std::string& operation, long long n = 1);

  /// The exposition text; `gauges` are extra lines (already formatted) appended at the end.
  std::string render(const std::string& gauges) const;

 private:
  struct Histogram {
    std::array<long long, kBuckets.size()> buckets{};
    long long count = 0;
    double sum = 0;
  };
  mutable std::mutex mu_;
  std::map<std::tuple<std::string, std::string, int>, long long> requests_;
  std::map<std::string, Histogram> latency_;
  std::map<std::string, long long> evaluations_;
};

}  // namespace cyclo::service
