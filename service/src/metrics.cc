#include "cyclo/service/metrics.h"

#include <sstream>

namespace cyclo::service {

void Metrics::observe_request(const std::string& route, const std::string& method, int status, double seconds) {
  std::lock_guard lock(mu_);
  ++requests_[{route, method, status}];
  Histogram& h = latency_[route];
  for (std::size_t i = 0; i < kBuckets.size(); ++i)
    if (seconds <= kBuckets[i]) ++h.buckets[i];
  ++h.count;
  h.sum += seconds;
}

void Metrics::count_evaluations(const std::string& operation, long long n) {
  std::lock_guard lock(mu_);
  evaluations_[operation] += n;
}

std::string Metrics::render(const std::string& gauges) const {
  std::ostringstream o;
  o.precision(10);
  std::lock_guard lock(mu_);
  o << "# HELP cyclo_http_requests_total HTTP requests answered, by route, method and status.\n"
       "# TYPE cyclo_http_requests_total counter\n";
  for (const auto& [k, n] : requests_) {
    const auto& [route, method, status] = k;
    o << "cyclo_http_requests_total{route=\"" << route << "\",method=\"" << method << "\",status=\"" << status
      << "\"} " << n << "\n";
  }
  o << "# HELP cyclo_http_request_duration_seconds Time from routing to response, by route.\n"
       "# TYPE cyclo_http_request_duration_seconds histogram\n";
  for (const auto& [route, h] : latency_) {
    for (std::size_t i = 0; i < kBuckets.size(); ++i)
      o << "cyclo_http_request_duration_seconds_bucket{route=\"" << route << "\",le=\"" << kBuckets[i] << "\"} "
        << h.buckets[i] << "\n";
    o << "cyclo_http_request_duration_seconds_bucket{route=\"" << route << "\",le=\"+Inf\"} " << h.count << "\n"
      << "cyclo_http_request_duration_seconds_sum{route=\"" << route << "\"} " << h.sum << "\n"
      << "cyclo_http_request_duration_seconds_count{route=\"" << route << "\"} " << h.count << "\n";
  }
  o << "# HELP cyclo_model_evaluations_total Operations evaluated with the rotor model, by operation.\n"
       "# TYPE cyclo_model_evaluations_total counter\n";
  for (const char* op : {"performance", "sensitivity", "optimisation", "sweep", "cam", "identification"}) {
    auto it = evaluations_.find(op);
    o << "cyclo_model_evaluations_total{operation=\"" << op << "\"} " << (it == evaluations_.end() ? 0 : it->second)
      << "\n";
  }
  o << gauges;
  return o.str();
}

}  // namespace cyclo::service
