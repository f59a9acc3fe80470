#include "core/errors.hpp"

#include <sstream>
#include <utility>

namespace graspcell {

namespace {

std::string format_what(const std::filesystem::path& file, int line, const std::string& key,
                        const std::string& message) {
  std::string what = file.string();
  if (line > 0) what += ":" + std::to_string(line);
  if (!what.empty()) what += ": ";
  if (!key.empty()) what += key + ": ";
  return what + message;
}

}  // namespace

namespace detail {

std::string fmt(double v) {
  std::ostringstream out;
  out.precision(12);
  out << v;
  return out.str();
}

}  // namespace detail

InputError::InputError(std::filesystem::path file, int line, std::string key, std::string message)
    : std::runtime_error(format_what(file, line, key, message)),
      file_(std::move(file)),
      line_(line),
      key_(std::move(key)),
      message_(std::move(message)) {}

}  // namespace graspcell
