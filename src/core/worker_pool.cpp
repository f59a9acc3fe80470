#include "core/worker_pool.hpp"

namespace graspcell {
namespace {

constexpr std::uint64_t kIndexBits = 32;
constexpr std::uint64_t kIndexMask = (std::uint64_t{1} << kIndexBits) - 1;

}  // namespace

WorkerPool::WorkerPool(size_t threads) {
  for (size_t t = 1; t < threads; ++t) workers_.emplace_back([this, t] { worker_loop(t); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  start_.notify_all();
  for (auto& w : workers_) w.join();
}

void WorkerPool::drain(std::uint64_t generation, const IndexedJob* job, size_t count, size_t worker) {
  for (;;) {
    // Compare-and-swap, not fetch_add: a worker late from an earlier
    // generation must not use up a ticket of the current one.
    std::uint64_t ticket = next_.load();
    do {
      if ((ticket >> kIndexBits) != (generation & kIndexMask) || (ticket & kIndexMask) >= count) return;
    } while (!next_.compare_exchange_weak(ticket, ticket + 1));
    const size_t i = static_cast<size_t>(ticket & kIndexMask);
    try {
      (*job)(i, worker);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!error_) error_ = std::current_exception();
    }
    if (completed_.fetch_add(1) + 1 == count) {
      std::lock_guard<std::mutex> lock(mutex_);
      done_.notify_all();
    }
  }
}

void WorkerPool::worker_loop(size_t worker) {
  std::uint64_t seen = 0;
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    start_.wait(lock, [&] { return stop_ || generation_ != seen; });
    if (stop_) return;
    seen = generation_;
    const auto* job = job_;
    const size_t count = count_;
    lock.unlock();
    drain(seen, job, count, worker);
    lock.lock();
  }
}

void WorkerPool::run(size_t count, const std::function<void(size_t)>& job) {
  run_on_workers(count, [&job](size_t i, size_t) { job(i); });
}

void WorkerPool::run_on_workers(size_t count, const IndexedJob& job) {
  if (count == 0) return;
  if (workers_.empty() || count == 1) {
    for (size_t i = 0; i < count; ++i) job(i, 0);
    return;
  }
  std::uint64_t generation;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = &job;
    count_ = count;
    generation = ++generation_;
    completed_ = 0;
    error_ = nullptr;
    next_ = (generation & kIndexMask) << kIndexBits;
  }
  start_.notify_all();
  drain(generation, &job, count, 0);
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [&] { return completed_.load() == count; });
  if (error_) std::rethrow_exception(error_);
}

}  // namespace graspcell
