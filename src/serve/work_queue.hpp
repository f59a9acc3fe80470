#pragma once
/// The service's bounded work: at most `workers + queue` requests admitted at
/// once (reading their body, waiting or running), `workers` threads that run
/// their jobs, each with its own Loop (loop/loop.hpp: one per thread).
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "loop/loop.hpp"

namespace graspcell {

/// Admission and workers of the service. Thread-safe.
class WorkQueue {
 public:
  /// A request's place: admitted while some copy of it lives (the handler's,
  /// and its job's until the job has returned or was dropped).
  class Ticket;

  /// Figures for GET /v1/health.
  struct Stats {
    int workers = 0;   ///< worker threads
    int capacity = 0;  ///< requests admitted at most: workers + queue
    int admitted = 0;  ///< requests admitted now
    int running = 0;   ///< jobs on a worker now
  };

  /// `workers` >= 1 threads; `queue` >= 0 requests admitted beyond them.
  WorkQueue(int workers, int queue);
  /// Lets the workers finish every job submitted (dropped ones are skipped), then joins them.
  ~WorkQueue();
  WorkQueue(const WorkQueue&) = delete;
  WorkQueue& operator=(const WorkQueue&) = delete;

  /// A place for one request, or nullptr when all are taken (HTTP 429).
  std::shared_ptr<Ticket> admit();

  /// Runs job(loop) on the next free worker, in submission order, and waits
  /// until it has returned (true) or `deadline` has passed (false): then a
  /// job not started yet never starts, and a running one runs on unobserved,
  /// keeping its ticket, until it returns (the caller cancels it: the
  /// service's jobs stop at the loop's next cancellation point). The job
  /// must catch its own exceptions and own what it touches.
  bool run(std::shared_ptr<Ticket> ticket, std::function<void(Loop&)> job,
           std::chrono::steady_clock::time_point deadline);

  Stats stats() const;

 private:
  struct Job;
  void worker();

  const int workers_;
  const int capacity_;
  mutable std::mutex mutex_;
  std::condition_variable work_;  ///< a job was queued, or stopping
  std::condition_variable done_;  ///< a job returned
  std::deque<std::shared_ptr<Job>> jobs_;  ///< under mutex_
  int admitted_ = 0;                       ///< under mutex_
  int running_ = 0;                        ///< under mutex_
  bool stopping_ = false;                  ///< under mutex_
  std::vector<std::thread> threads_;

  friend class Ticket;
};

}  // namespace graspcell
