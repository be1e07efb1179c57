// The HTTP service's wiring: admission, routing, authorisation, content negotiation, problems, logging and
// metrics around the routes of routes/*.cc, which call the operations of api/.
#include "cyclo/service/server.h"

#include "service_impl.h"

#include <httplib.h>
#include <malloc.h>
#include <sys/socket.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <iostream>
#include <map>
#include <sstream>

#include "cyclo/service/assets.h"

namespace cyclo::service {
namespace {

// ---- per-request context: a request is handled on one thread from pre-routing to the logger ----
struct RequestContext {
  bool active = false;
  Clock::time_point start;
  std::string id;
  std::string route = "unmatched";
  const Route* matched = nullptr;  ///< set by pre-routing for the handler
  std::smatch match;
};
thread_local RequestContext t_ctx;

std::string safe_request_id(const std::string& given) {
  if (given.empty() || given.size() > 64) return new_ulid();
  for (unsigned char c : given)
    if (!(std::isalnum(c) || c == '-' || c == '_' || c == '.')) return new_ulid();
  return given;
}

}  // namespace

Service::Impl::Impl(Config c)
    : config(std::move(c)),
      store_owner(open_store(config.database, config.data_dir)),
      store(*store_owner),
      admission(config.threads, config.max_queue),
      http(ConnectionLimits{.header_timeout = std::chrono::seconds(config.header_timeout_s),
                            .read_timeout = std::chrono::seconds(config.read_timeout_s),
                            .max_per_address = config.max_connections_per_address}) {
  if (!config.tokens_file.empty()) {
    std::string why;
    if (!tokens.load(config.tokens_file, &why)) throw std::runtime_error(why);
  }
  store.set_quota(config.store_quota_bytes);
  // rotor.aerofoil may name a stored aerofoil in every operation: the api resolves it through this.
  config.limits.aerofoils = [this](const std::string& name) -> std::optional<std::string> {
    auto a = store.aerofoil(name);
    if (!a) return std::nullopt;
    return a->aerodyn;
  };
  if (store.backend() == "postgresql") {
    // Replicas share the queue: jobs in chunks any replica claims, --sweep-threads workers here.
    jobs = std::make_unique<PgQueue>(PgQueueOptions{.uri = config.database,
                                                    .replica_id = config.replica_id,
                                                    .workers = config.limits.sweep_threads,
                                                    .lease_s = config.lease_s,
                                                    .max_queue = config.max_queue},
                                     chunk_plan(), [](std::exception_ptr ep) { return job_error(ep); });
  } else {
    jobs = std::make_unique<JobRunner>(store, config.max_queue, [](std::exception_ptr ep) { return job_error(ep); },
                                       Jobs::Observer{});
  }
  add_routes();
  configure_http();
}

json Service::Impl::job_error(std::exception_ptr ep) {
  const Problem p = map_exception(ep, "job");
  json e = {{"code", p.body.value("code", "internal")}, {"message", p.body.value("detail", "")}};
  if (p.body.contains("pointer")) e["pointer"] = p.body["pointer"];
  if (p.body.contains("errors")) e["errors"] = p.body["errors"];
  return e;
}

// ---- logging: a log line never throws (bytes that are not UTF-8, from a path say, become U+FFFD) ----
void Service::Impl::log_line(const json& line) noexcept {
  try {
    const std::string text = api::json_text(line) + "\n";
    std::lock_guard lock(log_mu);
    std::cerr << text << std::flush;
  } catch (...) {
    // Nothing may take the service down for a log line (out of memory, a closed stderr).
  }
}

// ---- problems: the only way an error reaches a client ----
void Service::Impl::send_problem(httplib::Response& res, const Problem& p) noexcept {
  try {
    if (p.log_as_error) {
      log_line({{"time", now_rfc3339()}, {"level", "error"}, {"request_id", t_ctx.id}, {"route", t_ctx.route},
                {"message", api::message_text(p.internal_message, 2000)}});
    }
    res.status = p.status;
    if (p.retry_after_s) res.set_header("Retry-After", std::to_string(*p.retry_after_s));
    if (!p.allow.empty()) res.set_header("Allow", p.allow);
    if (p.status == 401) res.set_header("WWW-Authenticate", p.challenge.empty() ? "Bearer realm=\"cyclo\"" : p.challenge);
    res.set_content(api::json_text(p.body), "application/problem+json");
  } catch (...) {
    send_fixed_500(res);
  }
}

void Service::Impl::send_fixed_500(httplib::Response& res) noexcept {
  try {
    res.status = 500;
    res.set_content(R"({"type":"urn:cyclo:problem:internal","title":"Internal Server Error","status":500,)"
                    R"("detail":"internal error","code":"internal","errors":[]})",
                    "application/problem+json");
  } catch (...) {
  }
}

void Service::Impl::send_current_exception(httplib::Response& res) noexcept {
  try {
    send_problem(res, map_exception(std::current_exception(), t_ctx.id));
  } catch (...) {
    send_fixed_500(res);
  }
}

void Service::Impl::budget_stopped(const hhc::Interrupted& e, const std::string& advice) const {
  switch (e.reason) {
    case hhc::Interrupted::Reason::kCancelled:
      throw ClientGone();
    case hhc::Interrupted::Reason::kDeadline:
      throw HttpError(422, "too_much_work",
                      "the computation stopped at the deadline of " + std::to_string(config.request_deadline_s) +
                          " s (--request-deadline-s) after " + std::to_string(e.evaluations) + " model evaluations; " +
                          advice);
    case hhc::Interrupted::Reason::kEvaluations:
      break;
  }
  throw HttpError(422, "too_much_work",
                  "the computation needs more than the " + std::to_string(config.request_max_evaluations) +
                      " model evaluations a synchronous request may run (--request-max-evaluations); " + advice);
}

JobRunner::Work Service::Impl::job_work(const api::Operation& op) {
  return [this, &op](const json& request, const auto& progress, const std::atomic<bool>* cancel) {
    hhc::Budget budget;
    budget.deadline = Clock::now() + std::chrono::seconds(config.job_deadline_s);
    budget.cancelled = [cancel] { return cancel && cancel->load(); };
    api::Context context{.limits = config.limits, .calibrations = {}, .progress = progress, .cancel = cancel};
    context.limits.budget = &budget;
    try {
      api::Answer a = op.run(request, context);
      metrics.count_evaluations(op.name, a.model_evaluations);
      return a.document;
    } catch (const hhc::Interrupted& e) {
      if (e.reason == hhc::Interrupted::Reason::kCancelled) throw;
      throw HttpError(422, "too_much_work",
                      "the job stopped at its deadline of " + std::to_string(config.job_deadline_s) +
                          " s (--job-deadline-s) after " + std::to_string(e.evaluations) + " model evaluations; " +
                          smaller_advice());
    }
  };
}

void Service::Impl::authorize(const httplib::Request& req, Access access) const {
  if (!tokens.enabled() || access == Access::kOpen) return;
  if (access == Access::kRead && config.open_reads) return;
  const std::string header = req.get_header_value("Authorization");
  const std::string_view token = bearer_token(header);
  const Scope* scope = tokens.find(token);
  if (!scope) {
    HttpError e(401, "unauthorized",
                token.empty() ? "this operation needs an Authorization: Bearer token" : "unknown token");
    e.challenge = token.empty() ? "Bearer realm=\"cyclo\"" : "Bearer realm=\"cyclo\", error=\"invalid_token\"";
    throw e;
  }
  if (access == Access::kWrite && *scope != Scope::kWrite) {
    throw HttpError(403, "forbidden", "this token has the read scope; the operation needs write");
  }
}

httplib::Server::HandlerResponse Service::Impl::pre_route(const httplib::Request& req, httplib::Response& res) {
  // Range requests are not served (RFC 9110 lets a server ignore Range): httplib 0.11 would answer one
  // with status 200 and a slice of the body, a problem document included. The request is httplib's own
  // non-const object, handed to the handlers as const.
  const_cast<httplib::Request&>(req).ranges.clear();
  t_ctx.active = true;
  t_ctx.start = Clock::now();
  t_ctx.id = safe_request_id(req.get_header_value("X-Request-Id"));
  t_ctx.route = "unmatched";
  res.set_header("X-Request-Id", t_ctx.id);
  try {
    if (current_connection().reserve && !((req.method == "GET" || req.method == "HEAD") && (req.path == "/healthz" || req.path == "/livez"))) {
      HttpError e(503, "overloaded",
                  "every connection worker is busy; only /healthz and /livez are answered until one is free; retry later");
      e.retry_after_s = 1;
      throw e;
    }
    const Route& r = router.match(req, t_ctx.match);
    t_ctx.matched = &r;
    t_ctx.route = r.name;
    authorize(req, r.access);  // before the body is read
    if (r.json_body && (req.has_header("Content-Type") || has_body(req)) &&
        !is_json_media_type(req.get_header_value("Content-Type"))) {
      const std::string given = req.get_header_value("Content-Type");
      throw HttpError(415, "unsupported_media_type",
                      "the body must be JSON sent as Content-Type: application/json (charset UTF-8 if one is named); got " +
                          (given.empty() ? std::string("no Content-Type") : "'" + api::message_text(given, 80) + "'"));
    }
    return httplib::Server::HandlerResponse::Unhandled;
  } catch (...) {
    send_current_exception(res);
    if (has_body(req)) {  // answered before its body was read: the connection cannot carry another request
      res.set_header("Connection", "close");
      close_after_response();
    }
    return httplib::Server::HandlerResponse::Handled;
  }
}

void Service::Impl::dispatch(const httplib::Request& req, httplib::Response& res) {
  try {
    if (t_ctx.active && t_ctx.matched) {
      t_ctx.matched->handler(req, res, t_ctx.match);
    } else {
      std::smatch m;
      const Route& r = router.match(req, m);
      r.handler(req, res, m);
    }
  } catch (...) {
    send_current_exception(res);
  }
}

httplib::Server::HandlerResponse Service::Impl::on_error(const httplib::Request& req, httplib::Response& res) noexcept {
  try {
    return on_error_unguarded(req, res);
  } catch (...) {
    send_fixed_500(res);
    return httplib::Server::HandlerResponse::Handled;
  }
}

httplib::Server::HandlerResponse Service::Impl::on_error_unguarded(const httplib::Request&, httplib::Response& res) {
  if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
  Problem p;
  if (current_connection().timed_out) {
    p = make_problem(408, "request_timeout",
                     "the request did not arrive in time: its head within " + std::to_string(config.header_timeout_s) +
                         " s (--header-timeout-s), the whole request within " + std::to_string(config.read_timeout_s) +
                         " s (--read-timeout-s)");
    send_problem(res, p);
    return httplib::Server::HandlerResponse::Handled;
  }
  switch (res.status) {
    case 413:
      p = make_problem(413, "payload_too_large",
                       "the request body exceeds " + std::to_string(config.max_body_bytes) + " bytes");
      break;
    case 414:
      p = make_problem(414, "uri_too_long", "the request URI is too long");
      break;
    case 404:
      p = make_problem(404, "not_found", "no such resource");
      break;
    case 416:  // a Range header httplib cannot parse; ranges are not served anyway
      p = make_problem(400, "bad_request", "malformed HTTP request: the Range header cannot be read");
      break;
    default:
      p = make_problem(res.status, res.status < 500 ? "bad_request" : "internal",
                       res.status < 500 ? "malformed HTTP request" : "internal error");
  }
  send_problem(res, p);
  return httplib::Server::HandlerResponse::Handled;
}

void Service::Impl::on_logged(const httplib::Request& req, const httplib::Response& res) noexcept {
  try {
    const auto end = Clock::now();
    const auto start = t_ctx.active ? t_ctx.start : end;
    const double seconds = std::chrono::duration<double>(end - start).count();
    const std::string route = t_ctx.active ? t_ctx.route : "unmatched";
    metrics.observe_request(route, req.method, res.status, seconds);
    log_line({{"time", now_rfc3339()},
              {"level", "info"},
              {"request_id", t_ctx.active ? t_ctx.id : ""},
              {"remote", req.remote_addr},
              {"method", req.method},
              {"path", req.path},
              {"route", route},
              {"status", res.status},
              {"bytes", res.body.size()},
              {"duration_ms", std::round(seconds * 1e6) / 1e3}});
  } catch (...) {
  }
  t_ctx = RequestContext{};
  // A request that moved large documents leaves large free blocks in the heap; hand them back to the
  // system rather than keep the peak resident (README: Limits, memory).
  if (req.body.size() + res.body.size() > (256u << 10)) malloc_trim(0);
}

void Service::Impl::on_refused(const std::string& remote, int status, const std::string& code) noexcept {
  try {
    metrics.observe_request("unmatched", "", status, 0.0);
    log_line({{"time", now_rfc3339()}, {"level", "info"}, {"remote", remote}, {"status", status}, {"code", code},
              {"message", "connection refused before a request was read"}});
  } catch (...) {
  }
}

void Service::Impl::configure_http() {
  // Connection workers: every compute slot and queue place, plus 4 for reads; 4 more are reserved for
  // /healthz while all of those are held, and an idle keep-alive connection gives its worker up to a new
  // connection (connections.h).
  const std::size_t pool = static_cast<std::size_t>(config.threads + config.max_queue + 4);
  http.new_task_queue = [this, pool] { return new ConnectionPool(pool, 4, http.idle_connections()); };
  http.on_refused = [this](const std::string& remote, int status, const std::string& code) {
    on_refused(remote, status, code);
  };
  // SO_REUSEADDR only: httplib's default adds SO_REUSEPORT, with which a second service binds the same
  // port and silently takes half the connections. Without it a port in use is refused at start.
  http.set_socket_options([](socket_t sock) {
    int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  http.set_payload_max_length(config.max_body_bytes);
  // Headers and body go out in separate writes; without TCP_NODELAY, Nagle plus the client's delayed
  // ACK adds 40 ms to every keep-alive response.
  http.set_tcp_nodelay(true);
  http.set_keep_alive_timeout(5);
  http.set_read_timeout(30);
  http.set_write_timeout(30);
  http.set_pre_routing_handler(
      [this](const httplib::Request& req, httplib::Response& res) { return pre_route(req, res); });
  http.set_error_handler(httplib::Server::HandlerWithResponse(
      [this](const httplib::Request& req, httplib::Response& res) { return on_error(req, res); }));
  http.set_exception_handler([this](const auto&, auto& res, std::exception_ptr ep) {
    try {
      std::rethrow_exception(ep);
    } catch (...) {
      send_current_exception(res);
    }
  });
  http.set_logger([this](const auto& req, const auto& res) { on_logged(req, res); });
  const auto d = [this](const httplib::Request& req, httplib::Response& res) { dispatch(req, res); };
  http.Get(".*", d);
  http.Post(".*", d);
  http.Put(".*", d);
  http.Patch(".*", d);
  http.Delete(".*", d);
  http.Options(".*", d);
}

std::string Service::Impl::gauges() {
  std::ostringstream o;
  o << "# HELP cyclo_jobs Jobs in the store, by state.\n# TYPE cyclo_jobs gauge\n";
  for (const auto& [state, n] : store.job_counts()) o << "cyclo_jobs{state=\"" << state << "\"} " << n << "\n";
  o << "# HELP cyclo_compute_slots_busy Requests running model work now.\n# TYPE cyclo_compute_slots_busy gauge\n"
    << "cyclo_compute_slots_busy " << admission.busy() << "\n"
    << "# HELP cyclo_compute_slots Compute slots (--threads).\n# TYPE cyclo_compute_slots gauge\n"
    << "cyclo_compute_slots " << config.threads << "\n"
    << "# HELP cyclo_compute_queue_depth Requests waiting for a compute slot.\n"
       "# TYPE cyclo_compute_queue_depth gauge\n"
    << "cyclo_compute_queue_depth " << admission.waiting() << "\n"
    << "# HELP cyclo_cams_stored Cams in the store.\n# TYPE cyclo_cams_stored gauge\n"
    << "cyclo_cams_stored " << store.cam_count() << "\n"
    << "# HELP cyclo_store_info The store's backend (--database).\n# TYPE cyclo_store_info gauge\n"
    << "cyclo_store_info{backend=\"" << store.backend() << "\"} 1\n";
  return o.str();
}

void Service::Impl::add_routes() {
  // -- static: the contract, the two pages, their style sheet and ES modules (CYCLO_SERVICE_ASSETS) --
  for (const assets::Asset& a : assets::files()) {
    add("GET", std::string(a.url), Access::kOpen, [&a](const auto&, auto& res, const auto&) {
      res.set_content(std::string(a.body), std::string(a.content_type));
    });
  }
  // /healthz: ready to serve, the store answering (503 while it cannot be reached: a balancer or a readiness
  // probe sends nothing here then). /livez: the process answers, whatever the store does (a liveness probe: a
  // database outage must not restart every replica).
  add("GET", "/healthz", Access::kOpen, [this](const auto&, auto& res, const auto&) {
    const double up = std::chrono::duration<double>(Clock::now() - started).count();
    try {
      send_json(res, 200, {{"status", "ok"}, {"schema_version", store.schema_version()}, {"store", store.backend()}, {"uptime_s", up}});
    } catch (const std::exception& e) {
      res.set_header("Retry-After", "5");
      send_json(res, 503, {{"status", "unavailable"}, {"store", store.backend()}, {"reason", e.what()}, {"uptime_s", up}});
    }
  });
  add("GET", "/livez", Access::kOpen, [this](const auto&, auto& res, const auto&) {
    const double up = std::chrono::duration<double>(Clock::now() - started).count();
    send_json(res, 200, {{"status", "ok"}, {"uptime_s", up}});
  });
  add("GET", "/metrics", Access::kRead, [this](const auto&, auto& res, const auto&) {
    res.set_content(metrics.render(gauges()), "text/plain; version=0.0.4; charset=utf-8");
  });

  add_model_routes();
  add_calibration_routes();
  add_aerofoil_routes();
  add_cam_routes();
  add_campaign_routes();
  add_job_routes();
}

Service::Service(Config config) : impl_(std::make_unique<Impl>(std::move(config))) {
  if (impl_->store.interrupted_jobs() > 0) {
    impl_->log_line({{"time", now_rfc3339()},
                     {"level", "warning"},
                     {"message", "jobs left unfinished by the previous process were marked failed (interrupted)"},
                     {"jobs", impl_->store.interrupted_jobs()}});
  }
  impl_->backfill_run_models();
}

void Service::Impl::backfill_run_models() {
  // Runs stored before schema 4 get the model's prediction computed once, here, so that reads never run it.
  const auto missing = store.runs_without_model();
  if (missing.empty()) return;
  log_line({{"time", now_rfc3339()}, {"level", "info"}, {"message", "computing the model prediction of runs stored before schema 4"},
            {"runs", missing.size()}});
  std::map<std::string, std::optional<CampaignRecord>> campaigns;
  int failed = 0;
  for (const auto& r : missing) {
    auto& c = campaigns[r.campaign_id];
    if (!c) c = store.campaign(r.campaign_id);
    try {
      if (!c) throw std::runtime_error("no campaign " + r.campaign_id);
      store.set_run_model(r.id, api::campaign_model(c->request, r.hhc, config.limits));
    } catch (const std::exception& e) {
      ++failed;  // computed on its first read instead
      log_line({{"time", now_rfc3339()}, {"level", "warning"}, {"message", "no model prediction for a run"}, {"run", r.id},
                {"reason", api::message_text(e.what(), 300)}});
    }
  }
  if (failed) log_line({{"time", now_rfc3339()}, {"level", "warning"}, {"message", "runs left without a prediction"}, {"runs", failed}});
}

Service::~Service() = default;

int Service::bind() {
  Impl& s = *impl_;
  int port = s.config.port;
  if (port == 0) {
    port = s.http.bind_to_any_port(s.config.bind);
  } else if (!s.http.bind_to_port(s.config.bind, port)) {
    port = -1;
  }
  if (port < 0) {
    const int err = errno;
    throw std::runtime_error("cannot listen on " + s.config.bind + ":" + std::to_string(s.config.port) + ": " +
                             (err == EADDRINUSE ? std::string("the address is already in use (another service?)")
                                                : std::string(std::strerror(err))));
  }
  s.log_line({{"time", now_rfc3339()},
              {"level", "info"},
              {"message", "listening"},
              {"bind", s.config.bind},
              {"port", port},
              {"threads", s.config.threads},
              {"data_dir", s.config.data_dir},
              {"store", s.store.backend()},
              {"database", s.store.location()},
              {"auth", s.tokens.enabled() ? (s.config.open_reads ? "writes" : "all") : "off"}});
  return port;
}

void Service::serve() {
  impl_->http.listen_after_bind();  // returns after stop(), once the connection threads have finished
  impl_->jobs->stop();
  impl_->log_line({{"time", now_rfc3339()}, {"level", "info"}, {"message", "stopped"}});
}

void Service::stop() {
  // Jobs first: the running sweep stops at its next point and is recorded as interrupted, and new
  // sweeps get 503 shutting_down while the connection threads finish their requests.
  impl_->jobs->stop();
  impl_->http.stop();
}

}  // namespace cyclo::service
