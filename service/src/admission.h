// The admission gate for model work: --threads compute slots and at most --max-queue requests waiting for one.
#pragma once

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <utility>

#include "cyclo/service/problem.h"

namespace cyclo::service {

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

}  // namespace cyclo::service
