#include "experiment/progress.hpp"

#include <cmath>
#include <cstdio>
#include <string>

namespace graspcell {

namespace {

std::string duration_text(double s) {
  if (!std::isfinite(s)) return "?";
  const long t = std::lround(s);
  char buf[32];
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t / 60) % 60);
  else if (t >= 60)
    std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%lds", t);
  return buf;
}

}  // namespace

Progress::Progress(std::ostream& log, bool tty, int total, int already)
    : log_(log), tty_(tty), total_(total), already_(already), done_(already) {
  start_ = last_print_ = std::chrono::steady_clock::now();
  last_decile_ = total_ > 0 ? 10 * done_ / total_ : 10;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    print_locked(false);
  }
  ticker_ = std::thread([this] { tick(); });
}

Progress::~Progress() { finish(); }

void Progress::tick() {
  std::unique_lock<std::mutex> lock(mutex_);
  const auto period = tty_ ? std::chrono::seconds(1) : std::chrono::seconds(10);
  while (!stopping_) {
    wake_.wait_for(lock, period);
    if (stopping_) break;
    if (std::chrono::steady_clock::now() - last_print_ >= period - std::chrono::milliseconds(50))
      print_locked(false);
  }
}

void Progress::scene_done(int trials, int lifted, bool failed) {
  const std::lock_guard<std::mutex> lock(mutex_);
  ++done_;
  trials_ += trials;
  lifted_ += lifted;
  failed_ += failed ? 1 : 0;
  const int decile = total_ > 0 ? 10 * done_ / total_ : 10;
  if (tty_ || decile > last_decile_) {
    last_decile_ = decile;
    print_locked(false);
  }
}

void Progress::finish() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_) return;
    stopping_ = true;
    print_locked(true);
  }
  wake_.notify_all();
  if (ticker_.joinable()) ticker_.join();
}

int Progress::done() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return done_;
}

void Progress::print_locked(bool final) {
  const auto now = std::chrono::steady_clock::now();
  last_print_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const int new_done = done_ - already_;
  const double rate = elapsed > 0 ? new_done / elapsed : 0.0;  // scenes per second, this run
  const double eta = rate > 0 ? (total_ - done_) / rate : INFINITY;
  char stats[200];
  std::snprintf(stats, sizeof stats, "%d/%d scenes, %d trials (%d lifted)%s, %.2f scenes/s, %s %s", done_, total_,
                trials_, lifted_, failed_ ? (", " + std::to_string(failed_) + " failed").c_str() : "", rate,
                final ? "elapsed" : "ETA", duration_text(final ? elapsed : eta).c_str());
  if (tty_) {
    constexpr int width = 24;
    const int filled = total_ > 0 ? width * done_ / total_ : width;
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(width, '.');
    log_ << "\r[" << bar << "] " << stats << "\033[K" << (final ? "\n" : "") << std::flush;
  } else {
    log_ << "experiment: " << stats << "\n" << std::flush;
  }
}

}  // namespace graspcell
