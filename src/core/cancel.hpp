#pragma once
/// Cancelling a run from another thread: a token the run checks at its
/// cancellation points (the loop: before each stage and before each lift
/// trial), and the exception it throws there once the token is set.
#include <atomic>
#include <stdexcept>
#include <string>

namespace graspcell {

/// Set once by whoever gives up on a run (e.g. the service at a request's
/// deadline); read by the run. Thread-safe; never unset.
class CancelToken {
 public:
  /// Asks the run to stop at its next cancellation point.
  void cancel() { cancelled_.store(true, std::memory_order_relaxed); }
  /// True once cancel() was called.
  bool cancelled() const { return cancelled_.load(std::memory_order_relaxed); }

 private:
  std::atomic<bool> cancelled_{false};
};

/// Thrown at a cancellation point once its token is set: the run stopped
/// there, its results so far are dropped. Not an InputError (the input was fine).
class Cancelled : public std::runtime_error {
 public:
  /// `where`: the cancellation point, e.g. "before the plan stage".
  explicit Cancelled(const std::string& where) : std::runtime_error("cancelled " + where) {}
};

/// Throws Cancelled(where) if `token` is given and set; else does nothing.
inline void check_cancelled(const CancelToken* token, const char* where) {
  if (token && token->cancelled()) throw Cancelled(where);
}

}  // namespace graspcell
