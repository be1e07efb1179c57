#include "cyclo/service/pg_queue.h"

#include <unistd.h>

#include <algorithm>
#include <random>

#include "cyclo/api/problem.h"
#include "cyclo/service/ids.h"
#include "cyclo/service/pg.h"

namespace cyclo::service {
namespace {

using pg::Param;

json parse_or_null(const pg::Result& r, int row, int col) {
  if (r.is_null(row, col)) return nullptr;
  return json::parse(r.text(row, col));
}

JobRecord record_of(const pg::Result& r, int row) {
  // id, kind, state, progress, created_at, updated_at, request, result, error, replicas
  JobRecord j;
  j.id = r.text(row, 0);
  j.kind = r.text(row, 1);
  j.state = r.text(row, 2);
  j.progress = r.float64(row, 3);
  j.created_at = r.text(row, 4);
  j.updated_at = r.text(row, 5);
  j.request = parse_or_null(r, row, 6);
  j.result = parse_or_null(r, row, 7);
  j.error = parse_or_null(r, row, 8);
  j.replicas = parse_or_null(r, row, 9);
  return j;
}

constexpr const char* kJobColumns =
    "id, kind, state, progress, created_at, updated_at, request, result, error, replicas";

bool unfinished(const std::string& state) { return state == "queued" || state == "running"; }

json abandoned_error(long index, int attempts) {
  return {{"code", "chunk_abandoned"},
          {"message", "chunk " + std::to_string(index) + " lost its lease " + std::to_string(attempts) +
                          " times (the replica running it stopped each time); the job is given up"}};
}

}  // namespace

std::string default_replica_id() {
  char host[256] = {0};
  if (gethostname(host, sizeof host - 1) != 0) std::snprintf(host, sizeof host, "replica");
  std::random_device rd;
  char suffix[9];
  std::snprintf(suffix, sizeof suffix, "%08x", static_cast<unsigned>(rd()));
  return std::string(host) + ":" + std::to_string(getpid()) + ":" + suffix;
}

PgQueue::PgQueue(PgQueueOptions options, ChunkPlan plan, ErrorMapper map_error, Observer on_finish)
    : options_(std::move(options)), plan_(std::move(plan)), map_error_(std::move(map_error)),
      on_finish_(std::move(on_finish)) {
  if (options_.replica_id.empty()) options_.replica_id = default_replica_id();
  give(std::make_unique<pg::Connection>(options_.uri));  // fails now, at start-up, when the database is not there
  for (int i = 0; i < options_.workers; ++i) workers_.emplace_back([this, i] { worker_loop(i); });
  heartbeat_ = std::thread([this] { heartbeat_loop(); });
}

PgQueue::~PgQueue() { stop(); }

std::unique_ptr<pg::Connection> PgQueue::take() {
  {
    std::lock_guard lock(mu_);
    if (!pool_.empty()) {
      auto c = std::move(pool_.back());
      pool_.pop_back();
      return c;
    }
  }
  return std::make_unique<pg::Connection>(options_.uri);
}

void PgQueue::give(std::unique_ptr<pg::Connection> c) {
  if (!c || !c->ok()) return;
  std::lock_guard lock(mu_);
  if (pool_.size() < 8) pool_.push_back(std::move(c));
}

template <class F>
auto PgQueue::with_connection(F&& f) {
  for (int attempt = 0;; ++attempt) {
    auto c = take();
    try {
      if constexpr (std::is_void_v<decltype(f(*c))>) {
        f(*c);
        give(std::move(c));
        return;
      } else {
        auto r = f(*c);
        give(std::move(c));
        return r;
      }
    } catch (const pg::Error& e) {
      if (c->ok()) give(std::move(c));
      if (attempt < 2 && (e.retryable() || e.connection_lost())) continue;
      throw;
    }
  }
}

JobRecord PgQueue::submit(const std::string& kind, const json& request, Work) {
  if (stopping()) throw api::OperationError(api::Refusal::kUnavailable, "shutting_down", "the service is stopping");
  JobRecord r;
  r.id = new_ulid();
  r.kind = kind;
  r.state = "queued";
  r.created_at = r.updated_at = now_rfc3339();
  r.request = request;
  const long chunks = plan_.chunks(kind, request);
  with_connection([&](pg::Connection& db) {
    pg::Transaction tx(db);
    const long long queued = db.exec("SELECT count(*) FROM jobs WHERE state = 'queued'").int64(0, 0);
    if (queued >= options_.max_queue) {
      api::OperationError e(api::Refusal::kTooMany, "too_many_jobs",
                            "the job queue is full (" + std::to_string(options_.max_queue) + " waiting); retry later");
      e.retry_after_s = 5;
      throw e;
    }
    db.exec("INSERT INTO jobs (id, kind, state, progress, created_at, updated_at, request, chunk_count) "
            "VALUES ($1, $2, 'queued', 0, $3, $3, $4, $5)",
            {r.id, kind, r.created_at, api::json_text(request), chunks});
    db.exec("INSERT INTO job_chunks (job_id, idx) SELECT $1, g FROM generate_series(0, $2::integer - 1) AS g",
            {r.id, chunks});
    tx.commit();  // acknowledged only once stored, with all its chunks
  });
  cv_.notify_all();
  return r;
}

std::optional<JobRecord> PgQueue::get(const std::string& id) {
  return with_connection([&](pg::Connection& db) -> std::optional<JobRecord> {
    const pg::Result r = db.exec(std::string("SELECT ") + kJobColumns + " FROM jobs WHERE id = $1", {id});
    if (r.rows() == 0) return std::nullopt;
    return record_of(r, 0);
  });
}

JobRecord PgQueue::cancel(const std::string& id) {
  JobRecord out = with_connection([&](pg::Connection& db) {
    pg::Transaction tx(db);
    const pg::Result j = db.exec(std::string("SELECT ") + kJobColumns + " FROM jobs WHERE id = $1 FOR UPDATE", {id});
    if (j.rows() == 0) throw api::OperationError(api::Refusal::kNotFound, "not_found", "no job " + id);
    JobRecord r = record_of(j, 0);
    if (!unfinished(r.state))
      throw api::OperationError(api::Refusal::kConflict, "job_finished", "job " + id + " has already ended (" + r.state + ")");
    const long n = db.exec("SELECT chunk_count FROM jobs WHERE id = $1", {id}).int64(0, 0);
    std::vector<json> parts(n);
    const pg::Result done = db.exec("SELECT idx, result FROM job_chunks WHERE job_id = $1 AND state = 'done'", {id});
    for (int i = 0; i < done.rows(); ++i) parts.at(done.int64(i, 0)) = json::parse(done.text(i, 1));
    try {
      r.result = plan_.assemble(r.kind, r.request, parts, true);
    } catch (...) {
      r.result = nullptr;  // the parts finished so far do not make a result (an operation not split)
    }
    r.state = "cancelled";
    r.updated_at = now_rfc3339();
    db.exec("UPDATE jobs SET state = 'cancelled', result = $2, updated_at = $3 WHERE id = $1",
            {id, r.result.is_null() ? Param() : Param(api::json_text(r.result)), r.updated_at});
    tx.commit();
    return r;
  });
  {
    std::lock_guard lock(mu_);
    for (const auto& run : running_)
      if (run->job_id == id) run->cancel = true;
  }
  if (on_finish_) on_finish_(out);
  return out;
}

int PgQueue::pending() {
  std::lock_guard lock(mu_);
  return static_cast<int>(running_.size());
}

std::optional<PgQueue::Claim> PgQueue::claim(pg::Connection& db) {
  for (;;) {
    pg::Transaction tx(db);
    const pg::Result r = db.exec(
        "SELECT c.job_id, c.idx, c.attempts, c.state, j.kind, j.request FROM job_chunks c JOIN jobs j ON j.id = c.job_id "
        "WHERE j.state IN ('queued', 'running') AND "
        "(c.state = 'queued' OR (c.state = 'running' AND c.lease_expires_at < now())) "
        "ORDER BY c.job_id, c.idx LIMIT 1 FOR UPDATE OF c SKIP LOCKED");
    if (r.rows() == 0) return std::nullopt;
    Claim c;
    c.job_id = r.text(0, 0);
    c.index = r.int64(0, 1);
    const long long attempts = r.int64(0, 2);
    const bool expired = r.text(0, 3) == "running";
    c.kind = r.text(0, 4);
    c.request = json::parse(r.text(0, 5));
    if (expired && attempts >= options_.max_attempts) {
      // The chunk's replicas died under it max_attempts times: give the job up (once: the state test).
      const std::string now = now_rfc3339();
      db.exec("UPDATE jobs SET state = 'failed', error = $2, updated_at = $3 WHERE id = $1 AND state IN ('queued', 'running')",
              {c.job_id, api::json_text(abandoned_error(c.index, static_cast<int>(attempts))), now});
      db.exec("UPDATE job_chunks SET state = 'failed', lease_owner = NULL WHERE job_id = $1 AND idx = $2",
              {c.job_id, c.index});
      tx.commit();
      continue;
    }
    db.exec("UPDATE job_chunks SET state = 'running', lease_owner = $3, "
            "lease_expires_at = now() + make_interval(secs => $4), attempts = attempts + 1 "
            "WHERE job_id = $1 AND idx = $2",
            {c.job_id, c.index, options_.replica_id, options_.lease_s});
    db.exec("UPDATE jobs SET state = 'running', updated_at = $2 WHERE id = $1 AND state = 'queued'",
            {c.job_id, now_rfc3339()});
    tx.commit();
    return c;
  }
}

void PgQueue::complete(pg::Connection& db, const Claim& c, const json& result) {
  pg::Transaction tx(db);
  // The job's row first: completions of one job's chunks are serialised, so exactly one sees them all done.
  const pg::Result j = db.exec("SELECT state, chunk_count FROM jobs WHERE id = $1 FOR UPDATE", {c.job_id});
  if (j.rows() == 0 || !unfinished(j.text(0, 0))) {  // cancelled or failed meanwhile: nothing to add
    release(db, c);
    tx.commit();
    return;
  }
  const long n = j.int64(0, 1);
  const long points = plan_.points ? plan_.points(c.kind, result) : 0;
  const pg::Result mine = db.exec(
      "UPDATE job_chunks SET state = 'done', result = $3, done_by = $4, points = $5, lease_owner = NULL, "
      "lease_expires_at = NULL WHERE job_id = $1 AND idx = $2 AND state = 'running' AND lease_owner = $4",
      {c.job_id, c.index, api::json_text(result), options_.replica_id, points});
  if (mine.affected() != 1) return;  // the lease was lost (another replica has the chunk now): drop this result
  const long done = db.exec("SELECT count(*) FROM job_chunks WHERE job_id = $1 AND state = 'done'", {c.job_id}).int64(0, 0);
  const std::string now = now_rfc3339();
  if (done < n) {
    db.exec("UPDATE jobs SET progress = greatest(progress, $2::float8), updated_at = $3 WHERE id = $1",
            {c.job_id, static_cast<double>(done) / static_cast<double>(n), now});
    tx.commit();
    return;
  }
  // The last chunk: assemble in index order, once.
  std::vector<json> parts(n);
  const pg::Result all = db.exec("SELECT idx, result FROM job_chunks WHERE job_id = $1 ORDER BY idx", {c.job_id});
  for (int i = 0; i < all.rows(); ++i) parts.at(all.int64(i, 0)) = json::parse(all.text(i, 1));
  json replicas = json::array();
  const pg::Result shares = db.exec(
      "SELECT done_by, count(*), coalesce(sum(points), 0) FROM job_chunks WHERE job_id = $1 GROUP BY done_by "
      "ORDER BY done_by",
      {c.job_id});
  for (int i = 0; i < shares.rows(); ++i)
    replicas.push_back({{"replica", shares.text(i, 0)}, {"chunks", shares.int64(i, 1)}, {"points", shares.int64(i, 2)}});
  JobRecord r;
  r.id = c.job_id;
  r.kind = c.kind;
  r.replicas = replicas;
  try {
    r.result = plan_.assemble(c.kind, c.request, parts, false);
    r.state = "succeeded";
  } catch (...) {
    r.state = "failed";
    r.error = map_error_(std::current_exception());
  }
  const pg::Result set = db.exec(
      "UPDATE jobs SET state = $2, progress = $3, result = $4, error = $5, updated_at = $6, owner = $7, replicas = $8 "
      "WHERE id = $1 AND state = 'running'",
      {c.job_id, r.state, r.state == "succeeded" ? 1.0 : static_cast<double>(done - 1) / static_cast<double>(n),
       r.result.is_null() ? Param() : Param(api::json_text(r.result)),
       r.error.is_null() ? Param() : Param(api::json_text(r.error)), now, options_.replica_id,
       api::json_text(replicas)});
  tx.commit();
  if (set.affected() == 1 && on_finish_) on_finish_(r);
}

void PgQueue::fail(pg::Connection& db, const Claim& c, const json& error) {
  pg::Transaction tx(db);
  const pg::Result mine = db.exec(
      "UPDATE job_chunks SET state = 'failed', error = $3, lease_owner = NULL WHERE job_id = $1 AND idx = $2 "
      "AND state = 'running' AND lease_owner = $4",
      {c.job_id, c.index, api::json_text(error), options_.replica_id});
  if (mine.affected() != 1) return;
  const pg::Result set = db.exec(
      "UPDATE jobs SET state = 'failed', error = $2, updated_at = $3, owner = $4 WHERE id = $1 AND state IN ('queued', 'running')",
      {c.job_id, api::json_text(error), now_rfc3339(), options_.replica_id});
  tx.commit();
  if (set.affected() == 1 && on_finish_) {
    JobRecord r;
    r.id = c.job_id;
    r.kind = c.kind;
    r.state = "failed";
    r.error = error;
    on_finish_(r);
  }
}

void PgQueue::release(pg::Connection& db, const Claim& c) {
  // Stopping: give the chunk back at once (its attempt not counted) rather than let its lease run out.
  db.exec("UPDATE job_chunks SET state = 'queued', lease_owner = NULL, lease_expires_at = NULL, "
          "attempts = greatest(attempts - 1, 0) WHERE job_id = $1 AND idx = $2 AND state = 'running' AND lease_owner = $3",
          {c.job_id, c.index, options_.replica_id});
}

void PgQueue::worker_loop(int) {
  std::unique_ptr<pg::Connection> db;
  while (!stopping()) {
    std::optional<Claim> c;
    try {
      if (!db || !db->ok()) db = std::make_unique<pg::Connection>(options_.uri);
      c = claim(*db);
    } catch (...) {  // the database is away: try again after the poll interval
      db.reset();
    }
    if (!c) {
      std::unique_lock lock(mu_);
      cv_.wait_for(lock, options_.poll, [&] { return stopping(); });
      continue;
    }
    auto run = std::make_shared<Running>();
    run->job_id = c->job_id;
    run->index = c->index;
    {
      std::lock_guard lock(mu_);
      running_.insert(run);
    }
    json result, error;
    bool ok = false;
    try {
      Running* live = run.get();
      result = plan_.run(c->kind, c->request, c->index,
                         [live](double f) { live->progress = std::clamp(f, 0.0, 1.0); }, &run->cancel);
      ok = true;
    } catch (...) {
      if (!run->cancel) error = map_error_(std::current_exception());
    }
    {
      std::lock_guard lock(mu_);
      running_.erase(run);
    }
    try {
      if (!db || !db->ok()) db = std::make_unique<pg::Connection>(options_.uri);
      if (run->cancel) {
        // Stopping (the chunk goes back to the queue), or the job was cancelled or failed elsewhere: nothing
        // of this chunk is kept.
        release(*db, *c);
      } else if (ok) {
        complete(*db, *c, result);
      } else {
        fail(*db, *c, error);
      }
    } catch (...) {
      // The database is away: the lease runs out and another replica (or this one) runs the chunk again.
      db.reset();
    }
  }
}

void PgQueue::heartbeat_loop() {
  std::unique_ptr<pg::Connection> db;
  // Every tick: the running chunks' progress into their jobs, and the end of their jobs (cancel flags); every
  // third of the lease: the leases.
  const auto tick = std::chrono::milliseconds(200);
  const auto renew = std::chrono::milliseconds(std::max(200, options_.lease_s * 1000 / 3));
  auto renewed = std::chrono::steady_clock::now();
  std::map<Running*, double> written;  // the progress last written per running chunk
  while (!stopping()) {
    {
      std::unique_lock lock(mu_);
      cv_.wait_for(lock, tick, [&] { return stopping(); });
      if (stopping()) return;
    }
    std::vector<std::shared_ptr<Running>> now;
    {
      std::lock_guard lock(mu_);
      now.assign(running_.begin(), running_.end());
    }
    std::map<Running*, double> still;
    for (const auto& run : now) still[run.get()] = written.count(run.get()) ? written[run.get()] : 0.0;
    written.swap(still);
    if (now.empty()) continue;
    try {
      if (!db || !db->ok()) db = std::make_unique<pg::Connection>(options_.uri);
      if (std::chrono::steady_clock::now() - renewed >= renew) {
        db->exec("UPDATE job_chunks SET lease_expires_at = now() + make_interval(secs => $2) "
                 "WHERE lease_owner = $1 AND state = 'running'",
                 {options_.replica_id, options_.lease_s});
        renewed = std::chrono::steady_clock::now();
      }
      std::string ids = "{";
      for (std::size_t i = 0; i < now.size(); ++i) ids += (i ? "," : "") + now[i]->job_id;
      ids += "}";
      const pg::Result ended =
          db->exec("SELECT id FROM jobs WHERE id = ANY($1::text[]) AND state NOT IN ('queued', 'running')", {ids});
      for (int i = 0; i < ended.rows(); ++i)
        for (auto& run : now)
          if (run->job_id == ended.text(i, 0)) run->cancel = true;
      for (auto& run : now) {
        const double f = run->progress.load();
        if (run->cancel || f < written[run.get()] + 0.005) continue;
        db->exec("UPDATE jobs SET progress = greatest(progress, least(1.0, ((SELECT count(*) FROM job_chunks "
                 "WHERE job_id = $1 AND state = 'done') + $2::float8) / chunk_count)) WHERE id = $1 AND state = 'running'",
                 {run->job_id, f});
        written[run.get()] = f;
      }
    } catch (...) {
      db.reset();  // the next tick tries again; a lease lost meanwhile is dropped at completion
    }
  }
}

void PgQueue::stop() {
  {
    std::lock_guard lock(mu_);
    if (stopping_.exchange(true)) return;
    for (const auto& run : running_) run->cancel = true;
  }
  cv_.notify_all();
  for (auto& w : workers_)
    if (w.joinable()) w.join();
  if (heartbeat_.joinable()) heartbeat_.join();
}

}  // namespace cyclo::service
