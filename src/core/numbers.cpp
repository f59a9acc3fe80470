#include "core/numbers.hpp"

#include <charconv>

namespace graspcell {

std::string format_shortest(double v) {
  // std::to_chars without a precision is the shortest round-trip form
  // (C++17; GCC >= 11). 32 characters hold any double's.
  char buffer[32];
  const std::to_chars_result r = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, r.ptr);
}

}  // namespace graspcell
