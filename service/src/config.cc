#include "cyclo/service/config.h"

#include "cyclo/service/store.h"

#include <charconv>
#include <sstream>
#include <thread>

namespace cyclo::service {
namespace {

enum class Kind { kString, kInt, kSize, kBool };

struct Flag {
  const char* name;  ///< without the leading "--"
  const char* env;
  Kind kind;
  const char* help;
  std::function<void(Config&, const std::string&)> set;
};

bool parse_long(const std::string& s, long long& v) {
  const char* b = s.data();
  const char* e = s.data() + s.size();
  auto r = std::from_chars(b, e, v);
  return r.ec == std::errc() && r.ptr == e;
}

bool parse_bool(const std::string& s, bool& v) {
  if (s == "1" || s == "true" || s == "yes" || s == "on") return v = true, true;
  if (s == "0" || s == "false" || s == "no" || s == "off") return v = false, true;
  return false;
}

const std::vector<Flag>& flags() {
  static const std::vector<Flag> list = {
      {"bind", "CYCLO_BIND", Kind::kString, "address to listen on (default 127.0.0.1; 0.0.0.0 for all)",
       [](Config& c, const std::string& v) { c.bind = v; }},
      {"port", "CYCLO_PORT", Kind::kInt, "TCP port (default 8080; 0 picks a free one)",
       [](Config& c, const std::string& v) { c.port = std::stoi(v); }},
      {"threads", "CYCLO_THREADS", Kind::kInt, "requests computed at once (default: number of cores)",
       [](Config& c, const std::string& v) { c.threads = std::stoi(v); }},
      {"data-dir", "CYCLO_DATA_DIR", Kind::kString, "directory of the SQLite store (default ./data)",
       [](Config& c, const std::string& v) { c.data_dir = v; }},
      {"database", "CYCLO_DATABASE", Kind::kString,
       "the store: sqlite:PATH, or a PostgreSQL URI postgresql://USER:PASSWORD@HOST:5432/DB that several replicas "
       "share (default: SQLite at <data-dir>/cyclo.db; the password is never printed)",
       [](Config& c, const std::string& v) { c.database = v; }},
      {"max-body-bytes", "CYCLO_MAX_BODY_BYTES", Kind::kSize, "largest request body accepted, else 413 (default 16777216: a 60 s rig record at 5 kHz as CSV is about 12 MB)",
       [](Config& c, const std::string& v) { c.max_body_bytes = std::stoull(v); }},
      {"max-queue", "CYCLO_MAX_QUEUE", Kind::kInt,
       "requests that may wait for a compute slot, else 503; sweeps that may wait, else 429 (default 16)",
       [](Config& c, const std::string& v) { c.max_queue = std::stoi(v); }},
      {"tokens-file", "CYCLO_TOKENS_FILE", Kind::kString,
       "bearer tokens, one 'TOKEN SCOPE' per line (SCOPE read or write); unset: no access control",
       [](Config& c, const std::string& v) { c.tokens_file = v; }},
      {"open-reads", "CYCLO_OPEN_READS", Kind::kBool, "with --tokens-file, let GET requests through without a token",
       [](Config& c, const std::string& v) { parse_bool(v, c.open_reads); }},
      {"max-steps-per-revolution", "CYCLO_MAX_STEPS_PER_REVOLUTION", Kind::kInt,
       "largest model.steps_per_revolution a request may ask for (default 3600)",
       [](Config& c, const std::string& v) { c.limits.max_steps_per_revolution = std::stoi(v); }},
      {"max-harmonic", "CYCLO_MAX_HARMONIC", Kind::kInt, "highest harmonic a request may name or report (default 64)",
       [](Config& c, const std::string& v) { c.limits.max_harmonic = std::stoi(v); }},
      {"max-sweep-points", "CYCLO_MAX_SWEEP_POINTS", Kind::kInt,
       "largest sweep grid, harmonics x amplitudes x phases (default 100000)",
       [](Config& c, const std::string& v) { c.limits.max_sweep_points = std::stol(v); }},
      {"sweep-threads", "CYCLO_SWEEP_THREADS", Kind::kInt, "threads one sweep job uses; with a PostgreSQL database, the job chunk workers this replica runs (default 2)",
       [](Config& c, const std::string& v) { c.limits.sweep_threads = std::stoi(v); }},
      {"lease-s", "CYCLO_LEASE_S", Kind::kInt,
       "with a PostgreSQL database: seconds a replica's claim on a job chunk lasts unless its heartbeat (every "
       "third of it) renews it; a dead replica's chunks are claimed again after it (default 30)",
       [](Config& c, const std::string& v) { c.lease_s = std::stoi(v); }},
      {"replica-id", "CYCLO_REPLICA_ID", Kind::kString,
       "with a PostgreSQL database: this replica's name in job chunk leases and shares (default host:pid:random)",
       [](Config& c, const std::string& v) { c.replica_id = v; }},
      {"max-hhc-inputs", "CYCLO_MAX_HHC_INPUTS", Kind::kInt, "most HHC inputs in one request (default 16)",
       [](Config& c, const std::string& v) { c.limits.max_hhc_inputs = std::stoi(v); }},
      {"request-deadline-s", "CYCLO_REQUEST_DEADLINE_S", Kind::kInt,
       "seconds of model work a synchronous request may use, else 422 too_much_work (default 30)",
       [](Config& c, const std::string& v) { c.request_deadline_s = std::stoi(v); }},
      {"request-max-evaluations", "CYCLO_REQUEST_MAX_EVALUATIONS", Kind::kInt,
       "model evaluations a synchronous request may run, else 422 too_much_work (default 5000)",
       [](Config& c, const std::string& v) { c.request_max_evaluations = std::stol(v); }},
      {"job-deadline-s", "CYCLO_JOB_DEADLINE_S", Kind::kInt,
       "seconds of model work a job may use, else it fails with too_much_work (default 3600)",
       [](Config& c, const std::string& v) { c.job_deadline_s = std::stoi(v); }},
      {"header-timeout-s", "CYCLO_HEADER_TIMEOUT_S", Kind::kInt,
       "seconds for a request's line and headers to arrive, else 408 (default 10)",
       [](Config& c, const std::string& v) { c.header_timeout_s = std::stoi(v); }},
      {"read-timeout-s", "CYCLO_READ_TIMEOUT_S", Kind::kInt,
       "seconds for a whole request, body included, to arrive, else 408 (default 60)",
       [](Config& c, const std::string& v) { c.read_timeout_s = std::stoi(v); }},
      {"max-connections-per-address", "CYCLO_MAX_CONNECTIONS_PER_ADDRESS", Kind::kInt,
       "open connections one client address may have, else 503 too_many_connections (default 16)",
       [](Config& c, const std::string& v) { c.max_connections_per_address = std::stoi(v); }},
      {"store-quota-bytes", "CYCLO_STORE_QUOTA_BYTES", Kind::kSize,
       "database size in use the store may reach, else 507 store_full (default 2147483648, 2 GiB)",
       [](Config& c, const std::string& v) { c.store_quota_bytes = std::stoull(v); }},
      {"max-cam-triangles", "CYCLO_MAX_CAM_TRIANGLES", Kind::kInt,
       "triangles of one cam's mesh, else 422 output_too_large (default 75000)",
       [](Config& c, const std::string& v) { c.limits.max_cam_triangles = std::stol(v); }},
      {"max-cam-bytes", "CYCLO_MAX_CAM_BYTES", Kind::kSize,
       "bytes of one cam's files (STL, 3MF, DXF, SVGs), else 422 output_too_large (default 5242880, 5 MiB)",
       [](Config& c, const std::string& v) { c.limits.max_cam_bytes = std::stoull(v); }},
  };
  return list;
}

bool check_value(const Flag& f, const std::string& v, std::string* why) {
  long long n = 0;
  bool b = false;
  switch (f.kind) {
    case Kind::kString:
      return true;
    case Kind::kInt:
      if (parse_long(v, n) && n >= 0 && n <= 1000000000) return true;
      break;
    case Kind::kSize:
      if (parse_long(v, n) && n > 0) return true;
      break;
    case Kind::kBool:
      if (parse_bool(v, b)) return true;
      break;
  }
  *why = std::string("--") + f.name + ": '" + v + "' is not a valid " +
         (f.kind == Kind::kBool ? "boolean (true/false)" : "non-negative integer");
  return false;
}

}  // namespace

bool Config::IsValid(std::string* why) const {
  if (port < 0 || port > 65535) return *why = "--port must be in [0, 65535]", false;
  if (threads < 0 || threads > 256) return *why = "--threads must be in [0, 256]", false;
  if (max_queue < 0 || max_queue > 10000) return *why = "--max-queue must be in [0, 10000]", false;
  if (data_dir.empty()) return *why = "--data-dir must not be empty", false;
  if (!valid_database(database, why)) return false;
  if (max_body_bytes < 1024) return *why = "--max-body-bytes must be at least 1024", false;
  if (limits.max_steps_per_revolution < 36) return *why = "--max-steps-per-revolution must be at least 36", false;
  if (limits.max_harmonic < 1) return *why = "--max-harmonic must be at least 1", false;
  if (limits.max_sweep_points < 1) return *why = "--max-sweep-points must be at least 1", false;
  if (limits.sweep_threads < 1 || limits.sweep_threads > 64) return *why = "--sweep-threads must be in [1, 64]", false;
  if (lease_s < 1 || lease_s > 3600) return *why = "--lease-s must be in [1, 3600]", false;
  if (request_deadline_s < 1) return *why = "--request-deadline-s must be at least 1", false;
  if (request_max_evaluations < 1) return *why = "--request-max-evaluations must be at least 1", false;
  if (job_deadline_s < 1) return *why = "--job-deadline-s must be at least 1", false;
  if (header_timeout_s < 1) return *why = "--header-timeout-s must be at least 1", false;
  if (read_timeout_s < header_timeout_s) return *why = "--read-timeout-s must be at least --header-timeout-s", false;
  if (max_connections_per_address < 1) return *why = "--max-connections-per-address must be at least 1", false;
  if (store_quota_bytes < (1u << 20)) return *why = "--store-quota-bytes must be at least 1048576 (1 MiB)", false;
  if (limits.max_cam_triangles < 1000) return *why = "--max-cam-triangles must be at least 1000", false;
  if (limits.max_cam_bytes < (1u << 16)) return *why = "--max-cam-bytes must be at least 65536", false;
  return true;
}

bool parse_config(const std::vector<std::string>& args, const EnvLookup& env, Config& out, std::string* why) {
  Config c;
  for (const auto& f : flags()) {
    if (auto v = env(f.env)) {
      if (!check_value(f, *v, why)) return *why = std::string(f.env) + " (" + *why + ")", false;
      f.set(c, *v);
    }
  }
  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string a = args[i];
    if (a == "--help" || a == "-h") {
      c.help = true;
      continue;
    }
    if (a.rfind("--", 0) != 0) return *why = "unexpected argument '" + a + "' (see --help)", false;
    std::string name = a.substr(2), value;
    bool has_value = false;
    if (auto eq = name.find('='); eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      has_value = true;
    }
    const Flag* flag = nullptr;
    for (const auto& f : flags())
      if (name == f.name) flag = &f;
    if (!flag) return *why = "unknown flag '--" + name + "' (see --help)", false;
    if (!has_value) {
      if (flag->kind == Kind::kBool) {
        value = "true";
      } else if (i + 1 < args.size()) {
        value = args[++i];
      } else {
        return *why = "--" + name + " needs a value", false;
      }
    }
    if (!check_value(*flag, value, why)) return false;
    flag->set(c, value);
  }
  if (c.threads == 0) c.threads = std::max(1u, std::thread::hardware_concurrency());
  if (!c.help && !c.IsValid(why)) return false;
  out = c;
  return true;
}

std::string usage_text() {
  std::ostringstream o;
  o << "usage: cyclo-service [--flag VALUE]...\n\n"
       "Serves the cyclo HTTP API (contract: GET /openapi.yaml), the web form at /, and stores cams and\n"
       "jobs in SQLite under the data directory, or in PostgreSQL (--database). Each flag may also be\n"
       "given by its environment variable; a flag wins over the variable. Stops cleanly on SIGTERM or SIGINT.\n\n"
       "flags:\n";
  for (const auto& f : flags()) {
    std::string left = std::string("  --") + f.name + (f.kind == Kind::kBool ? "[=BOOL]" : " VALUE");
    o << left << std::string(left.size() < 36 ? 36 - left.size() : 1, ' ') << f.help << "\n"
      << std::string(36, ' ') << "env " << f.env << "\n";
  }
  o << "  --help                            this text\n";
  return o.str();
}

}  // namespace cyclo::service
