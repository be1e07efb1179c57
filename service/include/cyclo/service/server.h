// cyclo-service: the HTTP front of the api/ operations (cpp-httplib), with the store, jobs, access
// control, metrics and the web form. The numerical core is reached only through api/ functions, with
// the same JSON documents as the CLI.
//
//   Service s(config);          // opens the store (migrating it), loads tokens; throws on failure
//   int port = s.bind();        // the bound port (useful with --port 0)
//   s.serve();                  // blocks until stop(); in-flight requests finish first
//
// Threads: cpp-httplib's connection pool has threads + max_queue + 4 threads. Model work runs on the
// connection thread, behind an admission gate of `threads` slots with `max_queue` waiting places; past
// that a request gets 503 overloaded with Retry-After, at once. Reads (cams, jobs, health, metrics) do
// not pass the gate. Sweeps run on one job thread with a queue of max_queue (429 beyond).
#pragma once

#include <memory>

#include "cyclo/service/config.h"

namespace cyclo::service {

class Service {
 public:
  explicit Service(Config config);
  ~Service();
  Service(const Service&) = delete;
  Service& operator=(const Service&) = delete;

  int bind();
  void serve();
  /// Cancels the running sweep (recorded as interrupted), stops accepting; serve() returns once the
  /// in-flight requests are answered. Thread-safe.
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cyclo::service
