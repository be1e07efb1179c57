// Asynchronous jobs (sweeps): a bounded queue served by one worker thread, persisted in the Store.
//
// States: queued -> running -> succeeded | failed | cancelled. A cancel of a queued job takes effect at
// once; of a running job it raises the cancel flag the work polls, and the job ends as cancelled
// (with the partial result the work returned, if any).
// Progress (0..1) is live in memory and written to the store at most once a second. On stop() the
// running job is cancelled and every unfinished job is recorded as failed with code "interrupted",
// as the Store does on start for jobs a killed process left behind.
#pragma once

#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include "cyclo/service/store.h"

namespace cyclo::service {

/// Where jobs run: in this process (JobRunner, the SQLite store) or in chunks on every replica sharing a
/// PostgreSQL database (PgQueue, pg_queue.h).
class Jobs {
 public:
  using Work = std::function<json(const json& request, const std::function<void(double)>& progress,
                                  const std::atomic<bool>* cancel)>;
  /// Turns the exception a job's work threw into its stored error document.
  using ErrorMapper = std::function<json(std::exception_ptr)>;
  /// Called once per finished job with its final state (for metrics).
  using Observer = std::function<void(const JobRecord&)>;

  virtual ~Jobs() = default;
  /// Queues a job; throws api::OperationError too_many_jobs (Refusal::kTooMany) when the queue is full,
  /// shutting_down (kUnavailable) while stopping. `work` runs it in process (a queue of chunks runs the
  /// job's operation by its kind instead).
  virtual JobRecord submit(const std::string& kind, const json& request, Work work) = 0;
  /// The job as stored, with live progress for a running one.
  virtual std::optional<JobRecord> get(const std::string& id) = 0;
  /// Requests cancellation; throws api::OperationError not_found (kNotFound) or job_finished (kConflict).
  virtual JobRecord cancel(const std::string& id) = 0;
  /// Jobs waiting plus running (in process), or chunks this replica runs now (a shared queue).
  virtual int pending() = 0;
  virtual void stop() = 0;
};

class JobRunner : public Jobs {
 public:
  JobRunner(Store& store, int max_queue, ErrorMapper map_error, Observer on_finish = {});
  ~JobRunner() override;

  JobRecord submit(const std::string& kind, const json& request, Work work) override;
  std::optional<JobRecord> get(const std::string& id) override;
  JobRecord cancel(const std::string& id) override;
  int pending() override;
  void stop() override;

 private:
  struct Live {
    JobRecord record;
    Work work;
    std::atomic<bool> cancel{false};
    std::atomic<double> progress{0.0};
  };
  void loop();
  void run(const std::shared_ptr<Live>& job);

  Store& store_;
  int max_queue_;
  ErrorMapper map_error_;
  Observer on_finish_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<std::shared_ptr<Live>> queue_;
  std::map<std::string, std::shared_ptr<Live>> live_;
  bool stopping_ = false;
  std::thread worker_;
};

}  // namespace cyclo::service
