#include "serve/work_queue.hpp"

#include <stdexcept>

namespace graspcell {

class WorkQueue::Ticket {
 public:
  explicit Ticket(WorkQueue& queue) : queue_(queue) {}
  ~Ticket() {
    const std::lock_guard<std::mutex> lock(queue_.mutex_);
    --queue_.admitted_;
  }
  Ticket(const Ticket&) = delete;
  Ticket& operator=(const Ticket&) = delete;

 private:
  WorkQueue& queue_;
};

struct WorkQueue::Job {
  std::function<void(Loop&)> work;
  std::shared_ptr<Ticket> ticket;  ///< released when the job is done with
  bool started = false;            ///< under mutex_
  bool dropped = false;            ///< under mutex_: past its deadline before it started
  bool done = false;               ///< under mutex_
};

WorkQueue::WorkQueue(int workers, int queue) : workers_(workers), capacity_(workers + queue) {
  if (workers < 1 || queue < 0) throw std::invalid_argument("WorkQueue: workers must be >= 1 and queue >= 0");
  for (int i = 0; i < workers; ++i) threads_.emplace_back([this] { worker(); });
}

WorkQueue::~WorkQueue() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  work_.notify_all();
  for (std::thread& t : threads_) t.join();
}

std::shared_ptr<WorkQueue::Ticket> WorkQueue::admit() {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (admitted_ >= capacity_ || stopping_) return nullptr;
  ++admitted_;
  return std::make_shared<Ticket>(*this);
}

bool WorkQueue::run(std::shared_ptr<Ticket> ticket, std::function<void(Loop&)> job,
                    std::chrono::steady_clock::time_point deadline) {
  auto j = std::make_shared<Job>();
  j->work = std::move(job);
  j->ticket = std::move(ticket);
  std::unique_lock<std::mutex> lock(mutex_);
  jobs_.push_back(j);
  work_.notify_one();
  if (done_.wait_until(lock, deadline, [&] { return j->done; })) return true;
  if (!j->started) j->dropped = true;
  return false;
}

WorkQueue::Stats WorkQueue::stats() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return {workers_, capacity_, admitted_, running_};
}

void WorkQueue::worker() {
  Loop loop;
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    work_.wait(lock, [&] { return stopping_ || !jobs_.empty(); });
    if (jobs_.empty()) return;
    const std::shared_ptr<Job> job = jobs_.front();
    jobs_.pop_front();
    if (job->dropped) {
      // Released outside the lock: the ticket's destructor takes it.
      std::shared_ptr<Ticket> ticket = std::move(job->ticket);
      lock.unlock();
      ticket.reset();
      lock.lock();
      continue;
    }
    job->started = true;
    ++running_;
    lock.unlock();
    job->work(loop);
    std::shared_ptr<Ticket> ticket = std::move(job->ticket);
    ticket.reset();
    lock.lock();
    --running_;
    job->done = true;
    done_.notify_all();
  }
}

}  // namespace graspcell
