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

class JobRunner {
 public:
  using Work = std::function<json(const json& request, const std::function<void(double)>& progress,
                                  const std::atomic<bool>* cancel)>;
  /// Turns the exception a job's work threw into its stored error document.
  using ErrorMapper = std::function<json(std::exception_ptr)>;
  /// Called once per finished job with its final state (for metrics).
  using Observer = std::function<void(const JobRecord&)>;

  JobRunner(Store& store, int max_queue, ErrorMapper map_error, Observer on_finish = {});
  ~JobRunner();

  /// Queues a job; throws api::OperationError too_many_jobs (Refusal::kTooMany) when the queue is full,
  /// shutting_down (kUnavailable) while stopping.
  JobRecord submit(const std::string& kind, const json& request, Work work);
  /// The job as stored, with live progress for a running one.
  std::optional<JobRecord> get(const std::string& id);
  /// Requests cancellation; throws api::OperationError not_found (kNotFound) or job_finished (kConflict).
  JobRecord cancel(const std::string& id);
  /// Jobs waiting plus running.
  int pending();
  void stop();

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
