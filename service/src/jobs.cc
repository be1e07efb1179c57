#include "cyclo/service/jobs.h"

#include <algorithm>
#include <chrono>

#include "cyclo/service/ids.h"
#include "cyclo/api/problem.h"

namespace cyclo::service {
namespace {

json interrupted_error() {
  return {{"code", "interrupted"}, {"message", "the service stopped before the job finished"}};
}

}  // namespace

JobRunner::JobRunner(Store& store, int max_queue, ErrorMapper map_error, Observer on_finish)
    : store_(store), max_queue_(max_queue), map_error_(std::move(map_error)), on_finish_(std::move(on_finish)) {
  worker_ = std::thread([this] { loop(); });
}

JobRunner::~JobRunner() { stop(); }

JobRecord JobRunner::submit(const std::string& kind, const json& request, Work work) {
  auto live = std::make_shared<Live>();
  live->record.id = new_ulid();
  live->record.kind = kind;
  live->record.state = "queued";
  live->record.created_at = live->record.updated_at = now_rfc3339();
  live->record.request = request;
  live->work = std::move(work);
  std::lock_guard lock(mu_);
  if (stopping_) throw api::OperationError(api::Refusal::kUnavailable, "shutting_down", "the service is stopping");
  if (static_cast<int>(queue_.size()) >= max_queue_) {
    api::OperationError e(api::Refusal::kTooMany, "too_many_jobs",
                "the job queue is full (" + std::to_string(max_queue_) + " waiting); retry later");
    e.retry_after_s = 5;
    throw e;
  }
  store_.put_job(live->record);  // acknowledged only once stored
  queue_.push_back(live);
  live_[live->record.id] = live;
  cv_.notify_one();
  return live->record;
}

std::optional<JobRecord> JobRunner::get(const std::string& id) {
  {
    std::lock_guard lock(mu_);
    if (auto it = live_.find(id); it != live_.end()) {
      JobRecord r = it->second->record;
      r.progress = it->second->progress.load();
      return r;
    }
  }
  return store_.job(id);
}

JobRecord JobRunner::cancel(const std::string& id) {
  std::unique_lock lock(mu_);
  auto it = live_.find(id);
  if (it == live_.end()) {
    lock.unlock();
    auto stored = store_.job(id);
    if (!stored) throw api::OperationError(api::Refusal::kNotFound, "not_found", "no job " + id);
    throw api::OperationError(api::Refusal::kConflict, "job_finished", "job " + id + " has already ended (" + stored->state + ")");
  }
  auto live = it->second;
  live->cancel = true;
  if (live->record.state == "queued") {
    for (auto q = queue_.begin(); q != queue_.end(); ++q)
      if (*q == live) {
        queue_.erase(q);
        break;
      }
    live->record.state = "cancelled";
    live->record.updated_at = now_rfc3339();
    store_.update_job(id, "cancelled", live->progress.load(), nullptr, nullptr);
    live_.erase(id);
    if (on_finish_) on_finish_(live->record);
  }
  JobRecord r = live->record;
  r.progress = live->progress.load();
  return r;
}

int JobRunner::pending() {
  std::lock_guard lock(mu_);
  return static_cast<int>(live_.size());
}

void JobRunner::loop() {
  for (;;) {
    std::shared_ptr<Live> job;
    {
      std::unique_lock lock(mu_);
      cv_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      job = queue_.front();
      queue_.pop_front();
      job->record.state = "running";
      job->record.updated_at = now_rfc3339();
    }
    try {
      run(job);
    } catch (...) {
      // run() records every outcome itself; nothing may end the job thread and with it the process.
      std::lock_guard lock(mu_);
      live_.erase(job->record.id);
    }
  }
}

void JobRunner::run(const std::shared_ptr<Live>& job) {
  const std::string id = job->record.id;
  // Progress writes are best effort: a store that fails now (disk full) must not end the job thread.
  const auto note = [&](double p) {
    try {
      store_.update_job(id, "running", p, nullptr, nullptr);
    } catch (...) {
    }
  };
  note(0.0);
  auto last_write = std::chrono::steady_clock::now();
  const auto progress = [&](double p) {
    job->progress = std::clamp(p, 0.0, 1.0);
    const auto now = std::chrono::steady_clock::now();
    if (now - last_write > std::chrono::seconds(1)) {
      last_write = now;
      note(job->progress.load());
    }
  };
  json result, error;
  std::string state;
  try {
    result = job->work(job->record.request, progress, &job->cancel);
    state = job->cancel ? "cancelled" : "succeeded";
    if (state == "succeeded") job->progress = 1.0;
  } catch (...) {
    if (job->cancel) {
      state = "cancelled";
    } else {
      state = "failed";
      error = map_error_(std::current_exception());
    }
  }
  bool stopping;
  {
    std::lock_guard lock(mu_);
    stopping = stopping_;
  }
  if (state == "cancelled" && stopping) {  // cancelled by shutdown, not by a client
    state = "failed";
    result = nullptr;
    error = interrupted_error();
  }
  try {
    store_.update_job(id, state, job->progress.load(), result, error);
  } catch (...) {
    // The result cannot be stored (quota, disk): the job fails with the store's reason, which is small.
    state = "failed";
    result = nullptr;
    error = map_error_(std::current_exception());
    try {
      store_.update_job(id, state, job->progress.load(), nullptr, error);
    } catch (...) {
    }
  }
  std::lock_guard lock(mu_);
  job->record.state = state;
  job->record.result = result;
  job->record.error = error;
  job->record.updated_at = now_rfc3339();
  live_.erase(id);
  if (on_finish_) on_finish_(job->record);
}

void JobRunner::stop() {
  std::vector<std::shared_ptr<Live>> left;
  {
    std::lock_guard lock(mu_);
    if (stopping_) return;
    stopping_ = true;
    for (auto& [id, live] : live_) live->cancel = true;
    left.assign(queue_.begin(), queue_.end());
    queue_.clear();
  }
  cv_.notify_all();
  if (worker_.joinable()) worker_.join();
  for (auto& live : left) {
    try {
      store_.update_job(live->record.id, "failed", live->progress.load(), nullptr, interrupted_error());
    } catch (...) {
    }
    std::lock_guard lock(mu_);
    live_.erase(live->record.id);
  }
}

}  // namespace cyclo::service
