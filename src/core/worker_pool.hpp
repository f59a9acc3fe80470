#pragma once
/// A fixed pool of worker threads for any index loop (plan candidates, lift
/// trials, experiment scenes): threads are created once and reused.
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace graspcell {

/// Runs index loops on `threads` threads (the caller's included). Each call
/// of the job must write only its own slot: then the results do not depend
/// on the thread count or the schedule. Not reentrant.
class WorkerPool {
 public:
  /// `threads` >= 1: the caller plus threads - 1 workers.
  explicit WorkerPool(size_t threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  /// Calls job(i) for every i in [0, count), spread over the pool, and
  /// returns when all calls have returned. Indices are handed out one at a
  /// time (candidates differ widely in cost); the caller works too and does
  /// not wait for a worker that has not woken up yet. The first exception
  /// thrown by a call is rethrown here after every call has returned.
  void run(size_t count, const std::function<void(size_t)>& job);

  /// A job that is also told which worker runs it: `worker` in [0, threads()),
  /// 0 the caller.
  using IndexedJob = std::function<void(size_t index, size_t worker)>;

  /// As run(), with the worker's number: one worker's calls never overlap,
  /// so per-worker state (an OSMesa context, say) needs no lock.
  void run_on_workers(size_t count, const IndexedJob& job);

  size_t threads() const { return workers_.size() + 1; }

 private:
  void worker_loop(size_t worker);
  /// Takes tickets of generation `generation` and runs their jobs.
  void drain(std::uint64_t generation, const IndexedJob* job, size_t count, size_t worker);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_;
  std::condition_variable done_;
  const IndexedJob* job_ = nullptr;  ///< under mutex_
  size_t count_ = 0;                                  ///< under mutex_
  std::uint64_t generation_ = 0;                      ///< under mutex_; one per run()
  /// Tickets: generation (high 32 bits) and next index (low 32), taken by
  /// compare-and-swap, so a worker still holding an earlier generation's job
  /// can neither run nor use up a later generation's index.
  std::atomic<std::uint64_t> next_{0};
  std::atomic<size_t> completed_{0};  ///< calls of the current generation that returned
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace graspcell
