// cyclo-service configuration: command-line flags, each with an environment variable as its fallback.
//
//   Config c;
//   std::string why;
//   if (!parse_config(argc, argv, environ_lookup, c, &why)) { print why; exit 2; }
//
// Precedence: flag > environment variable > built-in default.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "cyclo/api/performance.h"

namespace cyclo::service {

struct Config {
  std::string bind = "127.0.0.1";
  int port = 8080;                         ///< 0 picks a free port (printed on stderr at start)
  int threads = 0;                         ///< compute slots; 0 means the number of cores
  std::string data_dir = "./data";
  std::size_t max_body_bytes = 16u << 20;  ///< larger request bodies get 413 (a 60 s rig record at 5 kHz as CSV is ~12 MB)
  int max_queue = 16;                      ///< requests waiting for a compute slot before 503; queued jobs before 429
  std::string tokens_file;                 ///< empty: no access control
  bool open_reads = false;                 ///< with tokens: GET operations need no token
  api::Limits limits;                      ///< work one request may ask for
  // Compute budget (README "Limits"): a synchronous request's model work, from its compute slot on.
  int request_deadline_s = 30;             ///< past it: 422 too_much_work
  long request_max_evaluations = 5000;     ///< model evaluations one synchronous request may run
  int job_deadline_s = 3600;               ///< a job's model work (sweeps, and requests sent with Prefer: respond-async)
  // The job queue on PostgreSQL (pg_queue.h): each replica runs limits.sweep_threads chunk workers.
  int lease_s = 30;                        ///< a chunk's lease, renewed every lease_s / 3 by its replica's heartbeat
  std::string replica_id;                  ///< empty: host:pid:random
  // Slow clients and connections.
  int header_timeout_s = 10;               ///< a request's line and headers, from its first byte (else 408)
  int read_timeout_s = 60;                 ///< the whole request, body included (else 408)
  int max_connections_per_address = 16;    ///< open connections from one client address (else 503)
  // Storage.
  std::string database;                    ///< "": SQLite at <data_dir>/cyclo.db; sqlite:PATH; postgresql://... (store.h)
  std::size_t store_quota_bytes = std::size_t(2) << 30;  ///< database pages in use (else 507 store_full)
  bool help = false;

  /// Checks ranges; false with a reason a person can act on.
  bool IsValid(std::string* why) const;
};

using EnvLookup = std::function<std::optional<std::string>(const std::string& name)>;

/// Reads flags (argv[1..]) over the environment; false with a message on a bad flag or value.
bool parse_config(const std::vector<std::string>& args, const EnvLookup& env, Config& out, std::string* why);

/// The --help text: every flag, its environment variable and default.
std::string usage_text();

}  // namespace cyclo::service
