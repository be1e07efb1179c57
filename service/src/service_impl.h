// The service's state and the members its parts share: server.cc wires the HTTP server (admission, routing,
// auth, problems, logging, metrics); routes/*.cc add the routes of one resource each.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

// The api headers (Eigen) before httplib's (<resolv.h> defines _res, a name Eigen's kernels use).
#include "cyclo/api/campaign.h"
#include "cyclo/api/cam.h"
#include "cyclo/api/hhc.h"
#include "cyclo/api/operations.h"
#include "cyclo/api/performance.h"
#include "cyclo/api/rig.h"
#include "cyclo/hhc/response.h"
#include "cyclo/service/auth.h"
#include "cyclo/service/config.h"
#include "cyclo/service/ids.h"
#include "cyclo/service/jobs.h"
#include "cyclo/service/pg_queue.h"
#include "cyclo/service/metrics.h"
#include "cyclo/service/problem.h"
#include "cyclo/service/server.h"
#include "cyclo/service/store.h"
#include "admission.h"
#include "connections.h"
#include "http.h"
#include "router.h"

namespace cyclo::service {

using Clock = std::chrono::steady_clock;

struct Service::Impl {
  Config config;
  std::unique_ptr<Store> store_owner;  ///< the backend --database names (open_store)
  Store& store;
  TokenTable tokens;
  Metrics metrics;
  Admission admission;
  std::unique_ptr<Jobs> jobs;  ///< in process (SQLite), or the queue the replicas share (PostgreSQL)
  GuardedServer http;
  Router router;
  std::mutex log_mu;
  Clock::time_point started = Clock::now();

  explicit Impl(Config c);

  // ---- the server (server.cc) ----
  static json job_error(std::exception_ptr ep);
  /// A log line never throws (bytes that are not UTF-8, from a path say, become U+FFFD).
  void log_line(const json& line) noexcept;
  /// Problems: the only way an error reaches a client.
  void send_problem(httplib::Response& res, const Problem& p) noexcept;
  /// The last resort when even a problem document could not be made (out of memory).
  static void send_fixed_500(httplib::Response& res) noexcept;
  /// The exception being handled as the problem it is, sent; never throws.
  void send_current_exception(httplib::Response& res) noexcept;
  void authorize(const httplib::Request& req, Access access) const;
  httplib::Server::HandlerResponse pre_route(const httplib::Request& req, httplib::Response& res);
  void dispatch(const httplib::Request& req, httplib::Response& res);
  /// Errors cpp-httplib produces itself (413, 400, 414), and 408 when the request did not arrive in time.
  httplib::Server::HandlerResponse on_error(const httplib::Request& req, httplib::Response& res) noexcept;
  httplib::Server::HandlerResponse on_error_unguarded(const httplib::Request&, httplib::Response& res);
  void on_logged(const httplib::Request& req, const httplib::Response& res) noexcept;
  /// Answers the connection layer wrote itself (503 too_many_connections, 408 before a request line).
  void on_refused(const std::string& remote, int status, const std::string& code) noexcept;
  void configure_http();
  std::string gauges();
  /// Every route: the static assets, /healthz, /metrics, then each resource's (routes/*.cc).
  void add_routes();
  void backfill_run_models();

  void add(const std::string& method, const std::string& path_template, Access access, Handler h) {
    router.add(method, path_template, access, std::move(h));
  }


  /// Model evaluations a result reports in its statistics (one when it reports none).

  // ---- compute budget ----

  /// Whether the client of the request this thread serves has closed its connection.
  static std::function<bool()> client_gone() {
    const int fd = current_connection().fd;
    return [fd] { return peer_closed(fd); };
  }

  /// A compute slot for this request; a request whose client leaves while it waits gives its place up.
  Admission::Ticket compute_slot() { return admission.enter(client_gone()); }

  std::string async_advice() const {
    return "submit it as a job instead: the same request with the header 'Prefer: respond-async' is answered 202 "
           "with the job (GET /v1/jobs/{id}), which may compute for " + std::to_string(config.job_deadline_s) +
           " s (--job-deadline-s)";
  }
  std::string cam_advice() const {
    return "for a cam from an optimisation, run the optimisation as a job (POST /v1/optimisations with 'Prefer: "
           "respond-async') and order the cam with its inputs as \"hhc\"";
  }
  static std::string smaller_advice() {
    return "ask for less work (fewer harmonics, fewer steps per revolution, a looser inflow tolerance)";
  }

  /// The problem for work a budget stopped: 422 too_much_work ending in `advice`; ClientGone when the
  /// client left (nobody is waiting for an answer).
  [[noreturn]] void budget_stopped(const hhc::Interrupted& e, const std::string& advice) const;

  /// Runs f(limits) under this request's budget, counted from now: the deadline, the evaluations and the
  /// presence of its client.
  template <class F>
  auto budgeted(const std::string& advice, F&& f) {
    hhc::Budget budget;
    budget.deadline = Clock::now() + std::chrono::seconds(config.request_deadline_s);
    budget.max_evaluations = config.request_max_evaluations;
    budget.cancelled = client_gone();
    api::Limits limits = config.limits;
    limits.budget = &budget;
    try {
      return f(static_cast<const api::Limits&>(limits));
    } catch (const hhc::Interrupted& e) {
      budget_stopped(e, advice);
    }
  }

  /// The same work as a job: bounded by the job deadline, cancelled with the job.
  JobRunner::Work job_work(const api::Operation& op);
  /// How the shared queue splits, runs and assembles a job of each kind (job_plan.cc): each chunk within the
  /// job deadline, on one thread.
  ChunkPlan chunk_plan();

  struct ModelOperation {
    const api::Operation* op = nullptr;                 ///< the api operation (its name labels the metrics)
    bool job = false;                                   ///< runs as a job with Prefer: respond-async
    std::function<void(const json&)> sync_check;        ///< refuses up front what a synchronous request may not ask
  };

  // ---- the routes of each resource (routes/*.cc) ----
  /// A model operation: read the body, take a compute slot, run the api function under the request's
  /// budget, count its model evaluations, answer 200 with its document. With a job kind, a request that
  /// says Prefer: respond-async is validated and queued as a job instead (202).
  void add_model_operation(const std::string& path, ModelOperation op);
  void add_model_routes();
  void add_cam_routes();
  void add_campaign_routes();
  void add_calibration_routes();
  void add_aerofoil_routes();
  void add_job_routes();
  json job_doc(const JobRecord& j) const;
  static json cam_doc(const CamSummary& c);
  void send_file(const std::smatch& m, httplib::Response& res, CamFile which, const char* type, const char* name,
                 bool attachment);

  /// Stored calibrations by name, for reductions that name one.
  /// Stored calibrations by name, for reductions that name one.
  api::CalibrationLookup calibration_lookup() {
    return [this](const std::string& name) -> std::optional<json> {
      auto c = store.calibration(name);
      if (!c) return std::nullopt;
      return c->axes;
    };
  }
};

}  // namespace cyclo::service
