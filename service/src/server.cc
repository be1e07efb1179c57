#include "cyclo/service/server.h"

#include <httplib.h>
#include <malloc.h>
#include <sys/socket.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <map>
#include <condition_variable>
#include <iostream>
#include <mutex>
#include <regex>
#include <sstream>

#include "cyclo/api/campaign.h"
#include "cyclo/api/performance.h"
#include "cyclo/api/rig.h"
#include "cyclo/service/assets.h"
#include "cyclo/service/auth.h"
#include "cyclo/service/ids.h"
#include "cyclo/service/jobs.h"
#include "cyclo/service/metrics.h"
#include "cyclo/service/problem.h"
#include "cyclo/service/store.h"

#include "cyclo/api/hhc.h"
#include "cyclo/api/cam.h"
#include "connections.h"

namespace cyclo::service {
namespace {

using Clock = std::chrono::steady_clock;
using api::Limits;

// ---- per-request context: a request is handled on one thread from pre-routing to the logger ----
struct Route;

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

// ---- admission gate for model work ----
class Admission {
 public:
  Admission(int slots, int queue) : slots_(slots), queue_(queue) {}

  class Ticket {
   public:
    explicit Ticket(Admission* a) : a_(a) {}
    Ticket(Ticket&& o) noexcept : a_(std::exchange(o.a_, nullptr)) {}
    ~Ticket() {
      if (a_) a_->leave();
    }

   private:
    Admission* a_;
  };

  /// Takes a slot, waiting for one among at most `queue` others; a waiter whose client has gone (`gone()`,
  /// polled every 200 ms) leaves the queue with ClientGone.
  Ticket enter(const std::function<bool()>& gone = {}) {
    std::unique_lock lock(mu_);
    if (busy_ >= slots_) {
      if (waiting_ >= queue_) {
        HttpError e(503, "overloaded",
                    "all " + std::to_string(slots_) + " compute slots are busy and " + std::to_string(queue_) +
                        " requests are waiting; retry later");
        e.retry_after_s = 1;
        throw e;
      }
      ++waiting_;
      while (!cv_.wait_for(lock, std::chrono::milliseconds(200), [&] { return busy_ < slots_; })) {
        if (gone && gone()) {
          --waiting_;
          throw ClientGone();
        }
      }
      --waiting_;
    }
    ++busy_;
    return Ticket(this);
  }
  int busy() {
    std::lock_guard lock(mu_);
    return busy_;
  }
  int waiting() {
    std::lock_guard lock(mu_);
    return waiting_;
  }

 private:
  void leave() {
    {
      std::lock_guard lock(mu_);
      --busy_;
    }
    cv_.notify_one();
  }
  std::mutex mu_;
  std::condition_variable cv_;
  int slots_, queue_;
  int busy_ = 0, waiting_ = 0;
};

enum class Access { kOpen, kRead, kWrite };

using Handler = std::function<void(const httplib::Request&, httplib::Response&, const std::smatch&)>;

struct Route {
  std::string method;
  std::string literal;  ///< the whole path when the template has no {parameter}
  std::regex pattern;
  std::string name;  ///< metrics label: the path template
  Access access;
  Handler handler;
  bool json_body = false;  ///< takes a JSON body: any body must be application/json (else 415)
};

void send_json(httplib::Response& res, int status, const json& body) {
  res.status = status;
  res.set_content(api::json_text(body), "application/json");
}

/// Whether a Content-Type names JSON: application/json, any case, with at most a UTF-8 charset.
bool is_json_media_type(const std::string& value) {
  std::string v;
  for (char c : value) v += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const auto semi = v.find(';');
  const auto trim = [](std::string t) {
    const auto b = t.find_first_not_of(" \t"), e = t.find_last_not_of(" \t");
    return b == std::string::npos ? std::string() : t.substr(b, e - b + 1);
  };
  if (trim(v.substr(0, semi)) != "application/json") return false;
  for (auto at = semi; at != std::string::npos;) {
    const auto next = v.find(';', at + 1);
    const std::string param = trim(v.substr(at + 1, next == std::string::npos ? std::string::npos : next - at - 1));
    at = next;
    if (param.rfind("charset=", 0) != 0) continue;
    std::string cs = param.substr(8);
    if (cs.size() >= 2 && cs.front() == '"' && cs.back() == '"') cs = cs.substr(1, cs.size() - 2);
    if (cs != "utf-8" && cs != "utf8") return false;
  }
  return true;
}

/// The HTTP message carries a body (a Content-Length above 0, or chunks).
bool has_body(const httplib::Request& req) {
  if (req.has_header("Transfer-Encoding")) return true;
  const std::string n = req.get_header_value("Content-Length");
  return !n.empty() && n.find_first_not_of('0') != std::string::npos;
}

/// Whether a Prefer header asks for an asynchronous answer (RFC 7240 respond-async).
bool prefers_async(const httplib::Request& req) {
  for (std::size_t i = 0, n = req.get_header_value_count("Prefer"); i < n; ++i) {
    std::string v = req.get_header_value("Prefer", i);
    for (auto& c : v) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    std::size_t at = 0;
    while ((at = v.find("respond-async", at)) != std::string::npos) {
      const bool start = at == 0 || v[at - 1] == ' ' || v[at - 1] == ',' || v[at - 1] == '\t';
      const std::size_t end = at + 13;
      if (start && (end == v.size() || v[end] == ',' || v[end] == ';' || v[end] == ' ')) return true;
      at = end;
    }
  }
  return false;
}

}  // namespace

struct Service::Impl {
  Config config;
  Store store;
  TokenTable tokens;
  Metrics metrics;
  Admission admission;
  JobRunner jobs;
  GuardedServer http;
  std::vector<Route> routes;
  std::mutex log_mu;
  Clock::time_point started = Clock::now();

  explicit Impl(Config c)
      : config(std::move(c)),
        store(config.data_dir),
        admission(config.threads, config.max_queue),
        jobs(store, config.max_queue, [](std::exception_ptr ep) { return job_error(ep); },
             {}),
        http(ConnectionLimits{.header_timeout = std::chrono::seconds(config.header_timeout_s),
                              .read_timeout = std::chrono::seconds(config.read_timeout_s),
                              .max_per_address = config.max_connections_per_address}) {
    if (!config.tokens_file.empty()) {
      std::string why;
      if (!tokens.load(config.tokens_file, &why)) throw std::runtime_error(why);
    }
    store.set_quota(config.store_quota_bytes);
    add_routes();
    configure_http();
  }

  static json job_error(std::exception_ptr ep) {
    const Problem p = map_exception(ep, "job");
    json e = {{"code", p.body.value("code", "internal")}, {"message", p.body.value("detail", "")}};
    if (p.body.contains("pointer")) e["pointer"] = p.body["pointer"];
    if (p.body.contains("errors")) e["errors"] = p.body["errors"];
    return e;
  }

  // ---- logging: a log line never throws (bytes that are not UTF-8, from a path say, become U+FFFD) ----
  void log_line(const json& line) noexcept {
    try {
      const std::string text = api::json_text(line) + "\n";
      std::lock_guard lock(log_mu);
      std::cerr << text << std::flush;
    } catch (...) {
      // Nothing may take the service down for a log line (out of memory, a closed stderr).
    }
  }

  // ---- problems: the only way an error reaches a client ----
  void send_problem(httplib::Response& res, const Problem& p) noexcept {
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

  /// The last resort when even a problem document could not be made (out of memory).
  static void send_fixed_500(httplib::Response& res) noexcept {
    try {
      res.status = 500;
      res.set_content(R"({"type":"urn:cyclo:problem:internal","title":"Internal Server Error","status":500,)"
                      R"("detail":"internal error","code":"internal","errors":[]})",
                      "application/problem+json");
    } catch (...) {
    }
  }

  /// The exception being handled as the problem it is, sent; never throws.
  void send_current_exception(httplib::Response& res) noexcept {
    try {
      send_problem(res, map_exception(std::current_exception(), t_ctx.id));
    } catch (...) {
      send_fixed_500(res);
    }
  }

  // ---- routing ----
  void add(const std::string& method, const std::string& path_template, Access access, Handler h) {
    // "{id}" in a template matches one path segment; the handler validates it.
    const std::string re = std::regex_replace(path_template, std::regex(R"(\{[a-z_]+\})"), "([^/]+)");
    const std::string literal = path_template.find('{') == std::string::npos ? path_template : std::string();
    routes.push_back({method, literal, std::regex(re), path_template, access, std::move(h), method == "POST"});
  }

  /// Model evaluations a result reports in its statistics (one when it reports none).
  static long long model_evaluations(const json& result) {
    if (result.contains("statistics") && result["statistics"].contains("model_evaluations") &&
        result["statistics"]["model_evaluations"].is_number())
      return result["statistics"]["model_evaluations"].get<long long>();
    return 1;
  }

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
  [[noreturn]] void budget_stopped(const hhc::Interrupted& e, const std::string& advice) const {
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
  JobRunner::Work job_work(json (*run)(const json&, const api::Limits&), std::string metric) {
    return [this, run, metric](const json& request, const auto&, const std::atomic<bool>* cancel) {
      hhc::Budget budget;
      budget.deadline = Clock::now() + std::chrono::seconds(config.job_deadline_s);
      budget.cancelled = [cancel] { return cancel && cancel->load(); };
      api::Limits limits = config.limits;
      limits.budget = &budget;
      try {
        json out = run(request, limits);
        metrics.count_evaluations(metric, model_evaluations(out));
        return out;
      } catch (const hhc::Interrupted& e) {
        if (e.reason == hhc::Interrupted::Reason::kCancelled) throw;
        throw HttpError(422, "too_much_work",
                        "the job stopped at its deadline of " + std::to_string(config.job_deadline_s) +
                            " s (--job-deadline-s) after " + std::to_string(e.evaluations) + " model evaluations; " +
                            smaller_advice());
      }
    };
  }

  struct ModelOperation {
    const char* metric = nullptr;                       ///< evaluations counted under this name (none when null)
    json (*run)(const json&, const api::Limits&) = nullptr;
    const char* job_kind = nullptr;                     ///< runs as a job with Prefer: respond-async; null: never
    std::function<void(const json&)> validate;          ///< decodes the request before a job is queued (422 at once)
    std::function<void(const json&)> sync_check;        ///< refuses up front what a synchronous request may not ask
  };

  /// A model operation: read the body, take a compute slot, run the api function under the request's
  /// budget, count its model evaluations, answer 200 with its document. With a job kind, a request that
  /// says Prefer: respond-async is validated and queued as a job instead (202).
  void add_model_operation(const std::string& path, ModelOperation op) {
    add("POST", path, Access::kWrite, [this, op](const auto& req, auto& res, const auto&) {
      const json body = body_of(req);
      if (op.job_kind && prefers_async(req)) {
        if (op.validate) op.validate(body);
        const JobRecord job = jobs.submit(op.job_kind, body, job_work(op.run, op.metric ? op.metric : op.job_kind));
        res.set_header("Location", "/v1/jobs/" + job.id);
        res.set_header("Preference-Applied", "respond-async");
        send_json(res, 202, job_doc(job));
        return;
      }
      if (op.sync_check) op.sync_check(body);
      auto ticket = compute_slot();
      json out = budgeted(op.job_kind ? async_advice() : smaller_advice(),
                          [&](const api::Limits& limits) { return op.run(body, limits); });
      if (op.metric) metrics.count_evaluations(op.metric, model_evaluations(out));
      send_json(res, 200, out);
    });
  }

  /// The route for this method and path; throws 404 / 405.
  const Route& match(const httplib::Request& req, std::smatch& m) const {
    std::string allow;
    const std::string method = req.method == "HEAD" ? "GET" : req.method;
    for (const auto& r : routes) {
      std::smatch mm;
      if (!r.literal.empty() ? r.literal != req.path : !std::regex_match(req.path, mm, r.pattern)) continue;
      if (r.method == method) {
        m = mm;
        return r;
      }
      if (allow.find(r.method) == std::string::npos) allow += (allow.empty() ? "" : ", ") + r.method;
    }
    if (allow.empty()) throw HttpError(404, "not_found", "no resource at " + req.path);
    HttpError e(405, "method_not_allowed", req.method + " is not allowed on " + req.path + " (allowed: " + allow + ")");
    e.allow = allow;
    throw e;
  }

  void authorize(const httplib::Request& req, Access access) const {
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

  httplib::Server::HandlerResponse pre_route(const httplib::Request& req, httplib::Response& res) {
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
      if (current_connection().reserve && !((req.method == "GET" || req.method == "HEAD") && req.path == "/healthz")) {
        HttpError e(503, "overloaded",
                    "every connection worker is busy; only /healthz is answered until one is free; retry later");
        e.retry_after_s = 1;
        throw e;
      }
      const Route& r = match(req, t_ctx.match);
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

  void dispatch(const httplib::Request& req, httplib::Response& res) {
    try {
      if (t_ctx.active && t_ctx.matched) {
        t_ctx.matched->handler(req, res, t_ctx.match);
      } else {
        std::smatch m;
        const Route& r = match(req, m);
        r.handler(req, res, m);
      }
    } catch (...) {
      send_current_exception(res);
    }
  }

  /// Errors cpp-httplib produces itself (413 body too large, 400 malformed HTTP, 414 URI too long), and
  /// 408 when the request did not arrive in time (the connection layer gave up reading it).
  httplib::Server::HandlerResponse on_error(const httplib::Request& req, httplib::Response& res) noexcept {
    try {
      return on_error_unguarded(req, res);
    } catch (...) {
      send_fixed_500(res);
      return httplib::Server::HandlerResponse::Handled;
    }
  }
  httplib::Server::HandlerResponse on_error_unguarded(const httplib::Request&, httplib::Response& res) {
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

  void on_logged(const httplib::Request& req, const httplib::Response& res) noexcept {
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

  /// Answers the connection layer wrote itself (503 too_many_connections, 408 before a request line).
  void on_refused(const std::string& remote, int status, const std::string& code) noexcept {
    try {
      metrics.observe_request("unmatched", "", status, 0.0);
      log_line({{"time", now_rfc3339()}, {"level", "info"}, {"remote", remote}, {"status", status}, {"code", code},
                {"message", "connection refused before a request was read"}});
    } catch (...) {
    }
  }

  void configure_http() {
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

  // ---- helpers for handlers ----
  static json body_of(const httplib::Request& req) { return api::parse_json(req.body); }

  static std::string id_param(const std::smatch& m, const char* what) {
    const std::string id = m[1].str();
    if (!is_ulid(id)) {
      throw HttpError(400, "invalid_id", "'" + api::message_text(id, 64) + "' is not a " + what +
                                             " id (26 characters of Crockford base32, a ULID)");
    }
    return id;
  }

  static void only_params(const httplib::Request& req, std::initializer_list<const char*> known) {
    for (const auto& [k, v] : req.params) {
      bool ok = false;
      for (const char* n : known) ok = ok || k == n;
      if (!ok) throw HttpError(400, "invalid_parameter", "unknown query parameter '" + api::message_text(k, 64) + "'");
    }
  }

  /// One page of a listing, newest first: ?limit (1..100, default 20) and ?cursor (the last id of the
  /// previous page). `list(n, cursor)` fetches up to n records; `doc` turns one into its document.
  template <typename List, typename Doc>
  static void send_page(const httplib::Request& req, httplib::Response& res, const std::string& path,
                        const std::string& what, List&& list, Doc&& doc) {
    only_params(req, {"limit", "cursor"});
    int limit = 20;
    if (req.has_param("limit")) {
      const std::string v = req.get_param_value("limit");
      const bool digits = !v.empty() && v.size() <= 3 && v.find_first_not_of("0123456789") == std::string::npos;
      limit = digits ? std::stoi(v) : 0;
      if (limit < 1 || limit > 100) throw HttpError(400, "invalid_parameter", "limit must be an integer in [1, 100]");
    }
    std::optional<std::string> cursor;
    if (req.has_param("cursor")) {
      cursor = req.get_param_value("cursor");
      if (!is_ulid(*cursor)) throw HttpError(400, "invalid_parameter", "cursor must be a " + what + " id from next_cursor");
    }
    auto records = list(limit + 1, cursor);
    const bool more = static_cast<int>(records.size()) > limit;
    if (more) records.pop_back();
    json items = json::array();
    for (const auto& r : records) items.push_back(doc(r));
    json out = {{"items", items}, {"next_cursor", nullptr}, {"next", nullptr}};
    if (more) {
      out["next_cursor"] = records.back().id;
      out["next"] = path + "?limit=" + std::to_string(limit) + "&cursor=" + records.back().id;
    }
    send_json(res, 200, out);
  }

  json job_doc(const JobRecord& j) const {
    json d = {{"id", j.id},
              {"kind", j.kind},
              {"state", j.state},
              {"progress", j.progress},
              {"created_at", j.created_at},
              {"updated_at", j.updated_at},
              {"links", {{"self", "/v1/jobs/" + j.id}, {"cancel", "/v1/jobs/" + j.id + "/cancel"}}}};
    if (!j.result.is_null()) d["result"] = j.result;
    if (!j.error.is_null()) d["error"] = j.error;
    return d;
  }

  static json cam_doc(const CamSummary& c) {
    const std::string base = "/v1/cams/" + c.id;
    return {{"id", c.id},
            {"created_at", c.created_at},
            {"links",
             {{"self", base}, {"stl", base + "/cam.stl"}, {"dxf", base + "/cam.dxf"}, {"preview", base + "/preview.svg"},
              {"departure", base + "/departure.svg"}}},
            {"manifest", c.manifest}};
  }

  void send_file(const std::smatch& m, httplib::Response& res, CamFile which, const char* type, const char* name,
                 bool attachment) {
    const std::string id = id_param(m, "cam");
    auto bytes = store.cam_file(id, which);
    if (!bytes) throw HttpError(404, "not_found", "no cam " + id);
    res.status = 200;
    res.set_header("Content-Disposition",
                   std::string(attachment ? "attachment" : "inline") + "; filename=\"cam-" + id + "-" + name + "\"");
    res.set_content(std::move(*bytes), type);
  }

  std::string gauges() {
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
      << "cyclo_cams_stored " << store.cam_count() << "\n";
    return o.str();
  }

  void add_routes() {
    // -- static: the contract, the two pages, their style sheet and ES modules (CYCLO_SERVICE_ASSETS) --
    for (const assets::Asset& a : assets::files()) {
      add("GET", std::string(a.url), Access::kOpen, [&a](const auto&, auto& res, const auto&) {
        res.set_content(std::string(a.body), std::string(a.content_type));
      });
    }
    add("GET", "/healthz", Access::kOpen, [this](const auto&, auto& res, const auto&) {
      const double up = std::chrono::duration<double>(Clock::now() - started).count();
      send_json(res, 200, {{"status", "ok"}, {"schema_version", store.schema_version()}, {"uptime_s", up}});
    });
    add("GET", "/metrics", Access::kRead, [this](const auto&, auto& res, const auto&) {
      res.set_content(metrics.render(gauges()), "text/plain; version=0.0.4; charset=utf-8");
    });

    // -- synchronous model operations --
    add_model_operation("/v1/performance", {.metric = "performance", .run = &api::run_performance});
    // -- measured data (the experimental loop's stateless steps) --
    add("POST", "/v1/reductions", Access::kWrite, [this](const auto& req, auto& res, const auto&) {
      const json body = body_of(req);
      auto ticket = compute_slot();
      send_json(res, 200, api::run_reduction(body, config.limits, calibration_lookup()));
    });
    add_calibration_routes();
    add_model_operation("/v1/identifications", {.metric = "identification", .run = &api::run_identification});
    add_hhc_routes();
    add_cam_routes();
    add_campaign_routes();

    // -- stored cams (reads) --
    add("GET", "/v1/cams", Access::kRead, [this](const auto& req, auto& res, const auto&) {
      send_page(req, res, "/v1/cams", "cam", [this](int n, const auto& c) { return store.list_cams(n, c); },
                [this](const auto& c) { return cam_doc(c); });
    });
    add("GET", "/v1/cams/{id}", Access::kRead, [this](const auto&, auto& res, const auto& m) {
      const std::string id = id_param(m, "cam");
      auto cam = store.cam(id);
      if (!cam) throw HttpError(404, "not_found", "no cam " + id);
      send_json(res, 200, cam_doc(*cam));
    });
    // Frees the cam's room in the store (its quota); a cam a campaign run names stays (409 cam_in_use).
    add("DELETE", "/v1/cams/{id}", Access::kWrite, [this](const auto&, auto& res, const auto& m) {
      const std::string id = id_param(m, "cam");
      std::string user;
      switch (store.delete_cam(id, &user)) {
        case CamDeletion::kNotFound:
          throw HttpError(404, "not_found", "no cam " + id);
        case CamDeletion::kInUse: {
          const auto slash = user.find('/');
          throw HttpError(409, "cam_in_use",
                          "cam " + id + " is the cam of run " + user.substr(slash + 1) + " of campaign " +
                              user.substr(0, slash) + ", which keeps it; delete that run first (DELETE /v1/campaigns/" +
                              user.substr(0, slash) + "/runs/" + user.substr(slash + 1) + ")");
        }
        case CamDeletion::kDeleted:
          break;
      }
      log_line({{"time", now_rfc3339()}, {"level", "info"}, {"message", "cam deleted"}, {"cam", id}});
      res.status = 204;
    });
    add("GET", "/v1/cams/{id}/cam.stl", Access::kRead, [this](const auto&, auto& res, const auto& m) {
      send_file(m, res, CamFile::kStl, "model/stl", "cam.stl", true);
    });
    add("GET", "/v1/cams/{id}/cam.dxf", Access::kRead, [this](const auto&, auto& res, const auto& m) {
      send_file(m, res, CamFile::kDxf, "image/vnd.dxf", "cam.dxf", true);
    });
    add("GET", "/v1/cams/{id}/preview.svg", Access::kRead, [this](const auto&, auto& res, const auto& m) {
      send_file(m, res, CamFile::kSvg, "image/svg+xml", "preview.svg", false);
    });
    add("GET", "/v1/cams/{id}/departure.svg", Access::kRead, [this](const auto&, auto& res, const auto& m) {
      send_file(m, res, CamFile::kDepartureSvg, "image/svg+xml", "departure.svg", false);
    });

    // -- jobs --
    add("GET", "/v1/jobs/{id}", Access::kRead, [this](const auto&, auto& res, const auto& m) {
      const std::string id = id_param(m, "job");
      auto job = jobs.get(id);
      if (!job) throw HttpError(404, "not_found", "no job " + id);
      send_json(res, 200, job_doc(*job));
    });
    const auto cancel = [this](const httplib::Request&, httplib::Response& res, const std::smatch& m) {
      const std::string id = id_param(m, "job");
      send_json(res, 202, job_doc(jobs.cancel(id)));
    };
    add("DELETE", "/v1/jobs/{id}", Access::kWrite, cancel);
    add("POST", "/v1/jobs/{id}/cancel", Access::kWrite, cancel);
  }

  void add_hhc_routes();
  void backfill_run_models();
  void add_cam_routes();
  void add_campaign_routes();
  void add_calibration_routes();

  /// Stored calibrations by name, for reductions that name one.
  api::CalibrationLookup calibration_lookup() {
    return [this](const std::string& name) -> std::optional<json> {
      auto c = store.calibration(name);
      if (!c) return std::nullopt;
      return c->axes;
    };
  }
};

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
              {"auth", s.tokens.enabled() ? (s.config.open_reads ? "writes" : "all") : "off"}});
  return port;
}

void Service::serve() {
  impl_->http.listen_after_bind();  // returns after stop(), once the connection threads have finished
  impl_->jobs.stop();
  impl_->log_line({{"time", now_rfc3339()}, {"level", "info"}, {"message", "stopped"}});
}

void Service::stop() {
  // Jobs first: the running sweep stops at its next point and is recorded as interrupted, and new
  // sweeps get 503 shutting_down while the connection threads finish their requests.
  impl_->jobs.stop();
  impl_->http.stop();
}

}  // namespace cyclo::service

namespace cyclo::service {

void Service::Impl::add_cam_routes() {
  // Order a cam: generated, checked, stored in one transaction, then acknowledged.
  add("POST", "/v1/cams", Access::kWrite, [this](const auto& req, auto& res, const auto&) {
    const json body = body_of(req);
    api::CamArtifacts art = [&] {
      auto ticket = compute_slot();
      return budgeted(cam_advice(), [&](const api::Limits& limits) { return api::run_cam(body, limits); });
    }();
    metrics.count_evaluations("cam");
    CamRecord rec{new_ulid(), now_rfc3339(), body, std::move(art.manifest), std::move(art.stl), std::move(art.dxf),
                  std::move(art.svg), std::move(art.departure_svg)};
    store.put_cam(rec);
    res.set_header("Location", "/v1/cams/" + rec.id);
    send_json(res, 201, cam_doc({rec.id, rec.created_at, rec.manifest}));
  });
  // Preview before ordering: the same document, generated as a draft (checks reported, not enforced),
  // nothing stored. The web form shows its groove preview and check list.
  add("POST", "/v1/cam-previews", Access::kWrite, [this](const auto& req, auto& res, const auto&) {
    const json body = body_of(req);
    api::CamArtifacts art = [&] {
      auto ticket = compute_slot();
      return budgeted(cam_advice(), [&](const api::Limits& limits) { return api::run_cam_preview(body, limits); });
    }();
    metrics.count_evaluations("cam");
    send_json(res, 200, {{"manifest", art.manifest}, {"preview_svg", art.svg}, {"departure_svg", art.departure_svg}});
  });
}

}  // namespace cyclo::service

namespace cyclo::service {

void Service::Impl::add_hhc_routes() {
  const api::Limits& limits = config.limits;
  add_model_operation("/v1/sensitivity",
                      {.metric = "sensitivity",
                       .run = &api::run_sensitivity,
                       .job_kind = "sensitivity",
                       .validate = [&limits](const json& body) { (void)api::decode_sensitivity_request(body, limits); }});
  // A synchronous optimisation may not ask for more evaluations than its budget allows: refused at once,
  // before any work, pointing at the member to lower (or at the job path).
  const auto sync_check = [this, &limits](const json& body) {
    const hhc::OptimisationOptions op = api::decode_optimisation_request(body, limits).options;
    const long budget = config.request_max_evaluations;
    const bool nlopt = op.method == hhc::Method::kNlopt, ipopt = op.method == hhc::Method::kIpopt;
    if ((nlopt && op.max_evaluations > budget) || (ipopt && op.max_iterations > budget)) {
      const char* member = nlopt ? "max_evaluations" : "max_iterations";
      const long asked = nlopt ? op.max_evaluations : op.max_iterations;
      throw HttpError(422, "too_much_work",
                      std::string("/optimisation/") + member + ": " + std::to_string(asked) +
                          (nlopt ? " evaluations are" : " iterations (each evaluates the model at least once) are") +
                          " more than the " + std::to_string(budget) +
                          " model evaluations a synchronous request may run (--request-max-evaluations); ask for at most " +
                          std::to_string(budget) + ", or " + async_advice(),
                      std::string("/optimisation/") + member);
    }
  };
  add_model_operation("/v1/optimisations",
                      {.metric = "optimisation",
                       .run = &api::run_optimisation,
                       .job_kind = "optimisation",
                       .validate = [&limits](const json& body) { (void)api::decode_optimisation_request(body, limits); },
                       .sync_check = sync_check});
  // A sweep is validated now (422 at once for a bad request), then run as a job within the job deadline;
  // a cancel returns the points finished so far.
  add("POST", "/v1/sweeps", Access::kWrite, [this, &limits](const auto& req, auto& res, const auto&) {
    const json body = body_of(req);
    (void)api::decode_sweep_request(body, limits);
    const JobRecord job = jobs.submit("sweep", body, [this](const json& request, const auto& progress,
                                                            const std::atomic<bool>* cancel) {
      hhc::Budget budget;
      budget.deadline = Clock::now() + std::chrono::seconds(config.job_deadline_s);
      api::Limits job_limits = config.limits;
      job_limits.budget = &budget;
      try {
        json out = api::run_sweep(request, job_limits, progress, cancel);
        metrics.count_evaluations("sweep", model_evaluations(out));
        return out;
      } catch (const hhc::Interrupted& e) {
        throw HttpError(422, "too_much_work",
                        "the sweep stopped at its deadline of " + std::to_string(config.job_deadline_s) +
                            " s (--job-deadline-s) after " + std::to_string(e.evaluations) +
                            " model evaluations; sweep fewer points (harmonics x count x phase_count)");
      }
    });
    res.set_header("Location", "/v1/jobs/" + job.id);
    send_json(res, 202, job_doc(job));
  });
}

}  // namespace cyclo::service

// ---- stored campaigns (the experimental loop, thesis 8.4.4) ----
namespace cyclo::service {

namespace {

using api::FieldError;
using api::Reader;
namespace code = api::code;

}  // namespace

void Service::Impl::add_campaign_routes() {
  const api::Limits& limits = config.limits;

  const auto campaign_doc = [](const CampaignRecord& c) {
    const std::string base = "/v1/campaigns/" + c.id;
    return json{{"id", c.id},
                {"created_at", c.created_at},
                {"name", c.name},
                {"case", c.request},
                {"harmonics", c.harmonics},
                {"calibration", c.calibration ? json(*c.calibration) : json(nullptr)},
                {"run_count", c.run_count},
                {"links",
                 {{"self", base},
                  {"runs", base + "/runs"},
                  {"identification", base + "/identification"},
                  {"perturbation_cams", base + "/perturbation-cams"},
                  {"confirmation_cams", base + "/confirmation-cams"}}}};
  };
  const auto run_doc = [](const RunRecord& r, const json& model) {
    return json{{"id", r.id},
                {"created_at", r.created_at},
                {"kind", r.kind},
                {"hhc", r.hhc},
                {"cam_id", r.cam_id ? json(*r.cam_id) : json(nullptr)},
                {"reduced", r.reduced},
                {"measured", r.vibration},
                {"model", model}};
  };
  // The model's vibration at a run's inputs (the campaign's case plus the run's hhc), as stored with the
  // run when it was posted. Reads never run the model: a run stored before schema 4 has its prediction
  // computed at start (backfill_run_models); should that have failed, it is computed here once and stored.
  const auto model_at = [this](const CampaignRecord& c, const RunRecord& r) {
    if (!r.model.is_null()) return r.model;
    auto ticket = compute_slot();
    json out = budgeted(smaller_advice(), [&](const api::Limits& limits) { return api::campaign_model(c.request, r.hhc, limits); });
    metrics.count_evaluations("performance");
    store.set_run_model(r.id, out);
    return out;
  };
  const auto find_campaign = [this](const std::smatch& m) {
    const std::string id = id_param(m, "campaign");
    auto c = store.campaign(id);
    if (!c) throw HttpError(404, "not_found", "no campaign " + id);
    return *c;
  };
  add("POST", "/v1/campaigns", Access::kWrite, [this, &limits, campaign_doc](const auto& req, auto& res, const auto&) {
    const api::CampaignRequest c = api::decode_campaign_request(
        body_of(req), limits, [this](const std::string& name) { return store.calibration(name).has_value(); });
    CampaignRecord rec{new_ulid(), now_rfc3339(), c.name, c.case_request, c.harmonics, 0, c.calibration};
    store.put_campaign(rec);
    res.set_header("Location", "/v1/campaigns/" + rec.id);
    send_json(res, 201, campaign_doc(rec));
  });

  add("GET", "/v1/campaigns", Access::kRead, [this, campaign_doc](const auto& req, auto& res, const auto&) {
    send_page(req, res, "/v1/campaigns", "campaign", [this](int n, const auto& c) { return store.list_campaigns(n, c); },
              campaign_doc);
  });

  add("GET", "/v1/campaigns/{id}", Access::kRead,
      [this, campaign_doc, run_doc, model_at, find_campaign](const auto&, auto& res, const auto& m) {
        const CampaignRecord c = find_campaign(m);
        json out = campaign_doc(c);
        json runs = json::array();
        for (const auto& r : store.runs(c.id)) runs.push_back(run_doc(r, model_at(c, r)));
        out["runs"] = runs;
        send_json(res, 200, out);
      });

  add("POST", "/v1/campaigns/{id}/runs", Access::kWrite,
      [this, run_doc, find_campaign](const auto& req, auto& res, const auto& m) {
        const CampaignRecord c = find_campaign(m);
        const json body = body_of(req);
        api::CampaignRun run = [&] {
          auto ticket = compute_slot();
          return budgeted(smaller_advice(), [&](const api::Limits& limits) {
            return api::read_campaign_run(c.request, body, limits, calibration_lookup(),
                                          c.calibration ? json(*c.calibration) : json(nullptr));
          });
        }();
        metrics.count_evaluations("performance");
        if (run.cam_id && (!is_ulid(*run.cam_id) || !store.cam(*run.cam_id)))
          throw FieldError(code::kInvalidValue, "/cam_id", "the id of a stored cam", api::brief(json(*run.cam_id)));
        RunRecord rec{new_ulid(), c.id, now_rfc3339(), api::to_string(run.kind), run.hhc, run.cam_id, run.vibration, run.reduction,
                      !run.reduction.is_null(), run.model};
        store.put_run(rec);
        res.set_header("Location", "/v1/campaigns/" + c.id + "/runs/" + rec.id);
        json out = run_doc(rec, run.model);
        out["warnings"] = run.warnings;
        send_json(res, 201, out);
      });

  const auto run_id_param = [](const std::smatch& m) {
    const std::string run_id = m[2].str();
    if (!is_ulid(run_id))
      throw HttpError(400, "invalid_id", "'" + api::message_text(run_id, 64) + "' is not a run id (26 characters of Crockford base32, a ULID)");
    return run_id;
  };
  // A run posted by mistake (the wrong kind, a second baseline) is removed; identification then uses the rest.
  add("DELETE", "/v1/campaigns/{id}/runs/{run_id}", Access::kWrite,
      [this, find_campaign, run_id_param](const auto&, auto& res, const auto& m) {
        const CampaignRecord c = find_campaign(m);
        const std::string run_id = run_id_param(m);
        if (!store.delete_run(c.id, run_id)) throw HttpError(404, "not_found", "no run " + run_id + " in campaign " + c.id);
        log_line({{"time", now_rfc3339()}, {"level", "info"}, {"message", "run deleted"}, {"campaign", c.id}, {"run", run_id}});
        res.status = 204;
      });
  add("GET", "/v1/campaigns/{id}/runs/{run_id}", Access::kRead,
      [this, run_doc, model_at, find_campaign, run_id_param](const auto&, auto& res, const auto& m) {
        const CampaignRecord c = find_campaign(m);
        const std::string run_id = run_id_param(m);
        for (const auto& r : store.runs(c.id, true)) {
          if (r.id != run_id) continue;
          json out = run_doc(r, model_at(c, r));
          out["reduction"] = r.reduction;
          send_json(res, 200, out);
          return;
        }
        throw HttpError(404, "not_found", "no run " + run_id + " in campaign " + c.id);
      });

  // Orders (generates, checks) every cam of `requests`, then stores them all in one transaction; the set
  // shares one budget (the request's deadline).
  const auto order_cams = [this](const std::vector<json>& requests) {
    std::vector<CamRecord> recs;
    hhc::Budget budget;
    budget.deadline = Clock::now() + std::chrono::seconds(config.request_deadline_s);
    budget.max_evaluations = config.request_max_evaluations;
    budget.cancelled = client_gone();
    api::Limits cam_limits = config.limits;
    cam_limits.budget = &budget;
    for (const auto& body : requests) {
      api::CamArtifacts art = [&] {
        auto ticket = compute_slot();
        try {
          return api::run_cam(body, cam_limits);
        } catch (const hhc::Interrupted& e) {
          budget_stopped(e, "order fewer cams at once");
        }
      }();
      metrics.count_evaluations("cam");
      recs.push_back({new_ulid(), now_rfc3339(), body, std::move(art.manifest), std::move(art.stl), std::move(art.dxf),
                      std::move(art.svg), std::move(art.departure_svg)});
    }
    store.put_cams(recs);
    std::vector<CamSummary> out;
    for (const auto& r : recs) out.push_back({r.id, r.created_at, r.manifest});
    return out;
  };

  add("POST", "/v1/campaigns/{id}/identification", Access::kWrite,
      [this, find_campaign, order_cams](const auto& req, auto& res, const auto& m) {
        const CampaignRecord c = find_campaign(m);
        const api::IdentificationParams params =
            api::decode_identification_params(req.body.empty() ? json::object() : body_of(req));
        std::vector<api::CampaignRunRef> runs;
        for (const auto& r : store.runs(c.id)) runs.push_back({r.id, *api::run_kind(r.kind), r.hhc, r.vibration.at("z")});
        // The workflow is the api's (the CLI's campaign runs the same); cams are ordered into the store.
        // The identification holds a compute slot; the cam, ordered after it, takes its own.
        std::optional<Admission::Ticket> ticket;
        ticket.emplace(compute_slot());
        const auto cut = [&](const json& cam_request) {
          ticket.reset();
          return cam_doc(order_cams({cam_request}).front());
        };
        json out = {{"campaign_id", c.id}};
        out.update(budgeted(smaller_advice(), [&](const api::Limits& limits) {
          return api::run_campaign_identification(c.request, c.harmonics, runs, params, limits, cut);
        }));
        ticket.reset();
        metrics.count_evaluations("identification");
        send_json(res, 200, out);
      });

  // A set of cams (perturbations, or confirmations around the optimum): all generated and checked, then
  // stored in one transaction; items in the set's order.
  using SetReader = std::vector<api::CamSetItem> (*)(const json&, const json&, const json&, const api::Limits&);
  const auto add_cam_set = [this, &limits, find_campaign, order_cams](const std::string& path, SetReader read, bool components) {
    add("POST", path, Access::kWrite, [this, &limits, find_campaign, order_cams, read, components](const auto& req, auto& res, const auto& m) {
      const CampaignRecord c = find_campaign(m);
      const json body = body_of(req);
      const auto set = read(c.request, c.harmonics, body, limits);
      std::vector<json> requests;
      for (const auto& p : set) requests.push_back(p.cam_request);
      const auto ordered = order_cams(requests);
      json items = json::array();
      for (std::size_t i = 0; i < ordered.size(); ++i) {
        json item = json::object();
        if (components) item["component"] = set[i].component;
        item["amplitude_deg"] = set[i].amplitude_deg;
        item["hhc"] = set[i].hhc;
        item["cam"] = cam_doc(ordered[i]);
        items.push_back(item);
      }
      json out = {{"campaign_id", c.id}, {"harmonic", body.at("harmonic")}};
      if (!components) out["phase_deg"] = body.at("phase_deg");
      out["items"] = items;
      send_json(res, 201, out);
    });
  };
  add_cam_set("/v1/campaigns/{id}/perturbation-cams", &api::perturbation_cam_requests, true);
  add_cam_set("/v1/campaigns/{id}/confirmation-cams", &api::confirmation_cam_requests, false);
}

}  // namespace cyclo::service

// ---- stored calibrations (the rig's transfer functions, thesis 4.5) ----
namespace cyclo::service {

void Service::Impl::add_calibration_routes() {
  const auto calibration_doc = [](const CalibrationRecord& c) {
    return json{{"id", c.id},
                {"name", c.name},
                {"created_at", c.created_at},
                {"description", c.description},
                {"axes", c.axes},
                {"links", {{"self", "/v1/calibrations/" + c.name}}}};
  };
  add("POST", "/v1/calibrations", Access::kWrite, [this, calibration_doc](const auto& req, auto& res, const auto&) {
    const json body = body_of(req);
    const json resolved = [&] {
      auto ticket = compute_slot();
      return api::run_calibration(body, config.limits, true);
    }();
    CalibrationRecord rec{new_ulid(), resolved.at("name").get<std::string>(), now_rfc3339(),
                          resolved.at("description").get<std::string>(), body, resolved.at("axes")};
    try {
      store.put_calibration(rec);
    } catch (const StoreConflict&) {
      throw HttpError(409, "name_taken",
                      "a calibration named '" + rec.name + "' is stored already; stored calibrations never change, so "
                      "give the new one its own name (a date, say)", "/name");
    }
    res.set_header("Location", "/v1/calibrations/" + rec.name);
    send_json(res, 201, calibration_doc(rec));
  });
  add("GET", "/v1/calibrations", Access::kRead, [this, calibration_doc](const auto& req, auto& res, const auto&) {
    send_page(req, res, "/v1/calibrations", "calibration",
              [this](int n, const auto& c) { return store.list_calibrations(n, c); }, calibration_doc);
  });
  add("GET", "/v1/calibrations/{name}", Access::kRead, [this, calibration_doc](const auto&, auto& res, const auto& m) {
    const std::string name = m[1].str();
    if (!api::valid_calibration_name(name))
      throw HttpError(400, "invalid_id", "'" + api::message_text(name, 64) + "' is not a calibration name (1-64 of A-Z a-z 0-9 . _ -)");
    auto c = store.calibration(name);
    if (!c) throw HttpError(404, "not_found", "no calibration " + name);
    send_json(res, 200, calibration_doc(*c));
  });
}

}  // namespace cyclo::service
