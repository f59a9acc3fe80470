#pragma once
/// Progress of an experiment on stderr: on a terminal a one-line bar redrawn
/// in place (scenes done/total, trials, rate, ETA); otherwise a plain line
/// every 10 s or every 10 % of the scenes.
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <ostream>
#include <thread>

namespace graspcell {

class Progress {
 public:
  /// `total` scenes, of which `already` were done by an earlier run.
  Progress(std::ostream& log, bool tty, int total, int already);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// A scene finished with `trials` trials, `lifted` of them lifted. Thread-safe.
  void scene_done(int trials, int lifted, bool failed);
  /// Stops the ticker and prints the last line.
  void finish();
  /// Scenes done, earlier runs included.
  int done() const;

 private:
  void print_locked(bool final);
  void tick();

  std::ostream& log_;
  bool tty_;
  int total_, already_;
  int done_ = 0, trials_ = 0, lifted_ = 0, failed_ = 0;
  int last_decile_ = 0;
  std::chrono::steady_clock::time_point start_, last_print_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::thread ticker_;
};

}  // namespace graspcell
