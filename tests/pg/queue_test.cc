// The job queue on PostgreSQL (cyclo/service/pg_queue.h): two queues in one process stand for two replicas on
// one database. The oracle for a chunked sweep is the same sweep run whole in process (api::operation).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "cyclo/api/chunked.h"
#include "cyclo/api/operations.h"
#include "cyclo/service/pg.h"
#include "cyclo/service/pg_queue.h"
#include "cyclo/service/pg_store.h"
#include "test_cluster.h"

namespace cyclo::service {
namespace {

using namespace std::chrono_literals;

// 2 harmonics x 5 amplitudes x 60 phases = 600 points: 12 chunks.
json sweep_request() {
  return json::parse(R"({"model": {"steps_per_revolution": 72},
                         "sweep": {"harmonics": [2, 3], "amplitudes_deg": {"min": 0, "max": 3, "count": 5},
                                   "phase_count": 60}})");
}

/// The plan the service uses (service/src/job_plan.cc), without the service: api/chunked.h's operations.
/// `fail_chunk`: a chunk index whose work throws (a deterministic failure); `slow`: a pause per chunk.
ChunkPlan plan(long fail_chunk = -1, std::chrono::milliseconds slow = 0ms) {
  ChunkPlan p;
  p.chunks = [](const std::string& kind, const json& request) {
    return api::chunked_operation(kind)->chunk_count(request, {});
  };
  p.run = [fail_chunk, slow](const std::string& kind, const json& request, long index,
                             const std::function<void(double)>&, const std::atomic<bool>* cancel) {
    if (index == fail_chunk) throw api::FieldError(api::code::kOutOfRange, "/sweep", "a chunk that fails", "chunk");
    std::this_thread::sleep_for(slow);
    api::Context c;
    c.limits.sweep_threads = 1;
    c.cancel = cancel;
    return api::chunked_operation(kind)->run_chunk(request, index, c);
  };
  p.points = [](const std::string&, const json& part) { return static_cast<long>(part["j"].size()); };
  p.assemble = [](const std::string& kind, const json& request, const std::vector<json>& parts, bool cancelled) {
    return api::chunked_operation(kind)->assemble(request, parts, cancelled, {}).document;
  };
  return p;
}

json error_doc(std::exception_ptr ep) {
  try {
    std::rethrow_exception(ep);
  } catch (const std::exception& e) {
    return {{"code", "error"}, {"message", e.what()}};
  }
}

PgQueueOptions options(const std::string& uri, const std::string& replica, int workers = 1) {
  return {.uri = uri, .replica_id = replica, .workers = workers, .lease_s = 2, .max_queue = 16, .max_attempts = 3,
          .poll = 50ms};
}

JobRecord wait_for_end(PgQueue& q, const std::string& id, std::chrono::seconds limit = 120s) {
  const auto until = std::chrono::steady_clock::now() + limit;
  for (;;) {
    auto j = q.get(id);
    if (!j) throw std::runtime_error("no job " + id);
    if (j->state != "queued" && j->state != "running") return *j;
    if (std::chrono::steady_clock::now() > until) throw std::runtime_error("job " + id + " still " + j->state);
    std::this_thread::sleep_for(50ms);
  }
}

class PgQueueTest : public ::testing::Test {
 protected:
  void SetUp() override {
    uri_ = test::pg::fresh_database("queue");
    PgStore migrate(uri_);  // schema 10, as a replica opening the database does
  }
  std::string uri_;
};

TEST_F(PgQueueTest, TwoReplicasWorkOneSweepAndItEqualsTheWholeSweep) {
  const json body = sweep_request();
  PgQueue a(options(uri_, "replica-a"), plan(-1, 20ms), error_doc);
  PgQueue b(options(uri_, "replica-b"), plan(-1, 20ms), error_doc);
  const JobRecord submitted = a.submit("sweep", body, {});
  EXPECT_EQ(submitted.state, "queued");
  const JobRecord done = wait_for_end(b, submitted.id);  // read through the other replica
  ASSERT_EQ(done.state, "succeeded") << done.error.dump();
  EXPECT_EQ(done.progress, 1.0);
  api::Context whole;
  whole.limits.sweep_threads = 2;
  const json oracle = api::operation("sweep").run(body, whole).document;
  EXPECT_EQ(done.result["harmonics"], oracle["harmonics"]);
  EXPECT_EQ(done.result["baseline"], oracle["baseline"]);
  EXPECT_EQ(done.result["statistics"]["points_done"], 600);
  // Shares: every chunk and point once, over the replicas that ran them.
  ASSERT_TRUE(done.replicas.is_array());
  long chunks = 0, points = 0;
  for (const json& r : done.replicas) {
    EXPECT_TRUE(r["replica"] == "replica-a" || r["replica"] == "replica-b") << r.dump();
    chunks += r["chunks"].get<long>();
    points += r["points"].get<long>();
  }
  EXPECT_EQ(chunks, 12);
  EXPECT_EQ(points, 600);
  pg::Connection db(uri_);
  EXPECT_EQ(db.exec("SELECT count(*) FROM job_chunks WHERE job_id = $1 AND state = 'done' AND attempts = 1",
                    {submitted.id}).int64(0, 0), 12);
  EXPECT_EQ(db.exec("SELECT count(*) FROM job_chunks WHERE lease_owner IS NOT NULL").int64(0, 0), 0);
}

TEST_F(PgQueueTest, AnExpiredLeaseIsClaimedAgainAndCounted) {
  const json body = sweep_request();
  std::string id;
  {
    // A replica that claimed chunk 4 and died: its lease ran out a second ago.
    PgQueue a(options(uri_, "replica-a", 0), plan(), error_doc);  // no workers: the job stays queued
    id = a.submit("sweep", body, {}).id;
  }
  pg::Connection db(uri_);
  db.exec("UPDATE job_chunks SET state = 'running', lease_owner = 'dead', attempts = 1, "
          "lease_expires_at = now() - interval '1 second' WHERE job_id = $1 AND idx = 4", {id});
  db.exec("UPDATE jobs SET state = 'running' WHERE id = $1", {id});
  PgQueue b(options(uri_, "replica-b", 2), plan(), error_doc);
  const JobRecord done = wait_for_end(b, id);
  ASSERT_EQ(done.state, "succeeded") << done.error.dump();
  EXPECT_EQ(done.result["statistics"]["points_done"], 600);
  EXPECT_EQ(db.exec("SELECT attempts, done_by FROM job_chunks WHERE job_id = $1 AND idx = 4", {id}).text(0, 1),
            "replica-b");
  EXPECT_EQ(db.exec("SELECT attempts FROM job_chunks WHERE job_id = $1 AND idx = 4", {id}).int64(0, 0), 2);
}

TEST_F(PgQueueTest, AChunkThatLosesItsLeaseTooOftenFailsTheJob) {
  std::string id;
  {
    PgQueue a(options(uri_, "replica-a", 0), plan(), error_doc);
    id = a.submit("sweep", sweep_request(), {}).id;
  }
  pg::Connection db(uri_);
  db.exec("UPDATE job_chunks SET state = 'running', lease_owner = 'dead', attempts = 3, "
          "lease_expires_at = now() - interval '1 second' WHERE job_id = $1 AND idx = 0", {id});
  PgQueue b(options(uri_, "replica-b"), plan(), error_doc);
  const JobRecord done = wait_for_end(b, id);
  EXPECT_EQ(done.state, "failed");
  EXPECT_EQ(done.error["code"], "chunk_abandoned");
  EXPECT_TRUE(done.result.is_null());
}

TEST_F(PgQueueTest, ADeterministicFailureFailsTheJobOnceWithItsError) {
  std::atomic<int> finished{0};
  const auto count = [&](const JobRecord& r) {
    if (r.state == "failed") ++finished;
  };
  PgQueue a(options(uri_, "replica-a", 2), plan(7), error_doc, count);
  PgQueue b(options(uri_, "replica-b", 2), plan(7), error_doc, count);
  const std::string id = a.submit("sweep", sweep_request(), {}).id;
  const JobRecord done = wait_for_end(b, id);
  EXPECT_EQ(done.state, "failed");
  EXPECT_EQ(done.error["code"], "error");
  EXPECT_NE(done.error["message"].get<std::string>().find("a chunk that fails"), std::string::npos);
  a.stop();
  b.stop();
  EXPECT_EQ(finished.load(), 1);
}

TEST_F(PgQueueTest, CancelFromAnyReplicaStopsTheRemainingChunks) {
  PgQueue a(options(uri_, "replica-a"), plan(-1, 300ms), error_doc);
  PgQueue b(options(uri_, "replica-b"), plan(-1, 300ms), error_doc);
  const std::string id = a.submit("sweep", sweep_request(), {}).id;
  // Wait for a chunk to finish, then cancel through the other replica.
  pg::Connection db(uri_);
  for (int i = 0; i < 200 && db.exec("SELECT count(*) FROM job_chunks WHERE job_id = $1 AND state = 'done'", {id}).int64(0, 0) == 0; ++i)
    std::this_thread::sleep_for(50ms);
  const JobRecord cancelled = b.cancel(id);
  EXPECT_EQ(cancelled.state, "cancelled");
  ASSERT_TRUE(cancelled.result.is_object());
  EXPECT_EQ(cancelled.result["status"], "cancelled");
  const long done_points = cancelled.result["statistics"]["points_done"].get<long>();
  EXPECT_GE(done_points, api::kSweepChunkPoints);
  EXPECT_LT(done_points, 600);
  std::this_thread::sleep_for(2s);  // the chunks that were running end; no new one starts
  const long left = db.exec("SELECT count(*) FROM job_chunks WHERE job_id = $1 AND state = 'queued'", {id}).int64(0, 0);
  EXPECT_GT(left, 0);
  EXPECT_EQ(db.exec("SELECT count(*) FROM job_chunks WHERE job_id = $1 AND state = 'running'", {id}).int64(0, 0), 0);
  EXPECT_EQ(a.get(id)->state, "cancelled");
  EXPECT_THROW(a.cancel(id), api::OperationError);
  EXPECT_THROW(a.cancel("01ZZZZZZZZZZZZZZZZZZZZZZZZ"), api::OperationError);
}

}  // namespace
}  // namespace cyclo::service
