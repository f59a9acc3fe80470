#pragma once
/// Wall-clock helpers for stage timings (the only non-deterministic figures a
/// run writes).
#include <chrono>

namespace graspcell {

/// Milliseconds of wall time since `start` (steady clock).
inline double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace graspcell
