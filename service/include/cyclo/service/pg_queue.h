// The job queue several replicas share on PostgreSQL (schema 10: jobs and job_chunks).
//
// A job is stored with its chunks in one transaction (api/chunked.h: a sweep's points in chunks of 50; an
// operation not split is one chunk). Every replica runs `workers` threads that claim chunks of any job:
//
//   BEGIN;
//   SELECT ... FROM job_chunks c JOIN jobs j ... WHERE j.state IN ('queued', 'running') AND (c.state = 'queued'
//     OR (c.state = 'running' AND c.lease_expires_at < now())) ORDER BY c.job_id, c.idx LIMIT 1
//     FOR UPDATE OF c SKIP LOCKED;
//   UPDATE job_chunks SET state = 'running', lease_owner = <replica>, lease_expires_at = now() + <lease>,
//     attempts = attempts + 1 ...;
//   COMMIT;
//
// Leases are the database's clock (now()), so the replicas' clocks do not matter. A heartbeat thread extends
// the leases of the chunks this replica runs every lease/3; every 200 ms it writes their progress into their
// jobs' (chunks done plus the running chunk's fraction, over chunks; never backwards) and raises the cancel flag of a running chunk whose
// job is no longer queued or running (cancelled from any replica, or failed). A replica that dies stops
// extending: its chunks' leases expire and another replica claims them again. A chunk whose lease expired
// `max_attempts` times fails its job (chunk_abandoned); a chunk whose work throws fails its job at once, with
// that error (a conditional UPDATE: once).
//
// A finished chunk is stored in a transaction that first locks its job's row (SELECT ... FOR UPDATE), so
// chunk completions of one job are serialised: the one that finds every chunk done assembles the job's result
// in index order and sets it with UPDATE jobs ... WHERE state = 'running' (exactly once; if that replica dies
// before COMMIT, nothing of it is kept, the chunk's lease expires and the next completion assembles). A chunk
// result stored under a lease this replica no longer holds is dropped (UPDATE ... WHERE lease_owner = me), so no
// point is counted twice. The job's `replicas` says, per replica id, how many chunks and points it ran.
//
// Cancel (any replica): in one transaction the job is locked, its finished chunks assembled as a cancelled
// result (a sweep: the points done) and the state set to cancelled; running chunks stop at their next point.
#pragma once

#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "cyclo/service/jobs.h"

namespace cyclo::service {

namespace pg {
class Connection;
}

/// How a job of a kind is split, run and put together again (the service's view of api/chunked.h).
struct ChunkPlan {
  /// Chunks of a valid request (>= 1).
  std::function<long(const std::string& kind, const json& request)> chunks;
  /// One chunk's result; throws the job's error. `progress` takes the chunk's fraction done (any thread); the
  /// cancel flag stops it early.
  std::function<json(const std::string& kind, const json& request, long index,
                     const std::function<void(double)>& progress, const std::atomic<bool>* cancel)>
      run;
  /// Grid points a chunk result holds (for the replicas' shares; 0 for an operation not split in points).
  std::function<long(const std::string& kind, const json& chunk)> points;
  /// The job's result from its chunk results in index order (null: not run; only when cancelled).
  std::function<json(const std::string& kind, const json& request, const std::vector<json>& chunks, bool cancelled)>
      assemble;
};

struct PgQueueOptions {
  std::string uri;         ///< the database (schema 10, migrated by the store)
  std::string replica_id;  ///< unique per process (config: --replica-id, default host:pid:random)
  int workers = 2;         ///< chunk worker threads (--sweep-threads); 0: this queue only submits and reads
  int lease_s = 30;        ///< --lease-s
  int max_queue = 16;      ///< queued jobs (all replicas) before 429
  int max_attempts = 3;    ///< leases a chunk may lose before its job fails
  std::chrono::milliseconds poll{200};  ///< an idle worker's wait before it looks again
};

class PgQueue : public Jobs {
 public:
  PgQueue(PgQueueOptions options, ChunkPlan plan, ErrorMapper map_error, Observer on_finish = {});
  ~PgQueue() override;

  JobRecord submit(const std::string& kind, const json& request, Work work) override;
  std::optional<JobRecord> get(const std::string& id) override;
  JobRecord cancel(const std::string& id) override;
  int pending() override;
  void stop() override;

  const std::string& replica_id() const { return options_.replica_id; }

 private:
  struct Running {
    std::string job_id;
    long index = 0;
    std::atomic<bool> cancel{false};
    std::atomic<double> progress{0.0};  ///< the chunk's own fraction done, written to the job by the heartbeat
  };
  struct Claim {
    std::string job_id, kind;
    long index = 0;
    json request;
  };
  void worker_loop(int n);
  void heartbeat_loop();
  std::optional<Claim> claim(pg::Connection& db);
  void complete(pg::Connection& db, const Claim& c, const json& result);
  void fail(pg::Connection& db, const Claim& c, const json& error);
  void release(pg::Connection& db, const Claim& c);
  /// Runs f on a pooled connection (retried once on a lost connection or a serialisation failure).
  template <class F>
  auto with_connection(F&& f);
  std::unique_ptr<pg::Connection> take();
  void give(std::unique_ptr<pg::Connection> c);
  bool stopping() const { return stopping_.load(); }

  PgQueueOptions options_;
  ChunkPlan plan_;
  ErrorMapper map_error_;
  Observer on_finish_;
  std::atomic<bool> stopping_{false};
  std::mutex mu_;  // running_, pool_
  std::condition_variable cv_;
  std::set<std::shared_ptr<Running>> running_;
  std::vector<std::unique_ptr<pg::Connection>> pool_;
  std::vector<std::thread> workers_;
  std::thread heartbeat_;
};

/// A replica id for this process: host name, process id and a random suffix (unique across restarts).
std::string default_replica_id();

}  // namespace cyclo::service
