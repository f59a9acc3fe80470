#include "parsing/yaml_reader.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>

#include "core/errors.hpp"

namespace graspcell {
namespace detail {

int edit_distance(const std::string& a, const std::string& b) {
  std::vector<int> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    int diagonal = row[0];
    row[0] = static_cast<int>(i);
    for (size_t j = 1; j <= b.size(); ++j) {
      const int up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

}  // namespace detail

namespace yaml {

using detail::edit_distance;
using detail::fmt;

bool Range::contains(double v) const {
  const bool lo_ok = lo_open ? v > lo : v >= lo;
  const bool hi_ok = hi_open ? v < hi : v <= hi;
  return lo_ok && hi_ok;
}

std::string Range::text() const {
  const bool has_lo = std::isfinite(lo);
  const bool has_hi = std::isfinite(hi);
  if (has_lo && has_hi) {
    return "in " + std::string(lo_open ? "(" : "[") + fmt(lo) + ", " + fmt(hi) + (hi_open ? ")" : "]");
  }
  if (has_lo) return std::string(lo_open ? "> " : ">= ") + fmt(lo);
  if (has_hi) return std::string(hi_open ? "< " : "<= ") + fmt(hi);
  return "finite";
}

namespace {

int line_of_mark(const YAML::Mark& mark) { return mark.is_null() ? 0 : mark.line + 1; }

// A key's value is reported at the key's line when the value is a container
// (its own mark is the first child's line) or null (its mark is past the key).
int value_line(const YAML::Node& key, const YAML::Node& value) {
  if (value.IsScalar()) return line_of_mark(value.Mark());
  return line_of_mark(key.Mark());
}

bool is_quoted(const YAML::Node& node) { return node.IsScalar() && node.Tag() == "!"; }

}  // namespace

Reader::Reader(std::filesystem::path file, const YAML::Node& node, std::string path, int line)
    : file_(std::move(file)),
      folder_(file_.parent_path()),
      node_(std::make_shared<const YAML::Node>(node)),
      path_(std::move(path)),
      line_(line) {}

bool Reader::is_mapping() const { return node_->IsMap(); }

Reader Reader::open(const std::filesystem::path& file, const std::filesystem::path& folder) {
  Reader reader = open(file);
  reader.folder_ = folder;
  return reader;
}

Reader Reader::open(const std::filesystem::path& file) {
  std::error_code ec;
  const auto status = std::filesystem::status(file, ec);
  if (!std::filesystem::exists(status)) throw InputError(file, 0, "", "file not found");
  if (!std::filesystem::is_regular_file(status)) throw InputError(file, 0, "", "not a regular file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file, 0, "", "cannot open file for reading");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(file, 0, "", "error while reading file");
  if (const auto nul = text.find('\0'); nul != std::string::npos) {
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(nul), '\n'));
    throw InputError(file, line, "", "binary data (NUL byte): not a YAML text file");
  }
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(file, line_of_mark(e.mark), "", "YAML syntax error: " + e.msg);
  }
  if (!root.IsDefined() || root.IsNull()) {
    throw InputError(file, 0, "", "file is empty (expected a mapping of keys)");
  }
  Reader reader(file, root, "", std::max(1, line_of_mark(root.Mark())));
  if (!root.IsMap()) reader.fail("the top level must be a mapping (key: value lines), got " + reader.describe());
  return reader;
}

std::string Reader::describe() const {
  switch (node_->Type()) {
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      return "nothing (null)";
    case YAML::NodeType::Scalar:
      return is_quoted(*node_) ? "the string \"" + node_->Scalar() + "\"" : "'" + node_->Scalar() + "'";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a mapping";
  }
  return "an unknown node";
}

void Reader::fail(const std::string& message) const { throw InputError(file_, line_, path_, message); }

void Reader::fail_at(const std::string& key, const std::string& message) const {
  throw InputError(file_, line_of(key), child_path(key), message);
}

std::string Reader::child_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

void Reader::require_mapping() const {
  if (!node_->IsMap()) fail("expected a mapping (key: value), got " + describe());
}

void Reader::keys(std::initializer_list<const char*> allowed) const {
  require_mapping();
  std::set<std::string> seen;
  for (auto it = node_->begin(); it != node_->end(); ++it) {
    const int line = line_of_mark(it->first.Mark());
    if (!it->first.IsScalar()) throw InputError(file_, line, path_, "keys must be plain names");
    const std::string key = it->first.Scalar();
    if (!seen.insert(key).second) throw InputError(file_, line, child_path(key), "duplicate key");
    const bool known = std::any_of(allowed.begin(), allowed.end(), [&](const char* k) { return key == k; });
    if (known) continue;
    std::string best;
    int best_distance = 1 << 30;
    std::string list;
    for (const char* k : allowed) {
      const int d = edit_distance(key, k);
      if (d < best_distance) {
        best_distance = d;
        best = k;
      }
      list += (list.empty() ? "" : ", ") + std::string(k);
    }
    std::string message = "unknown key '" + key + "'";
    const int tolerance = std::max<int>(2, static_cast<int>(key.size()) / 3);
    if (!best.empty() && best_distance <= tolerance) message += "; did you mean '" + best + "'?";
    message += " (allowed: " + list + ")";
    throw InputError(file_, line, child_path(key), message);
  }
}

std::optional<Reader> Reader::find(const std::string& key) const {
  require_mapping();
  for (auto it = node_->begin(); it != node_->end(); ++it) {
    if (it->first.IsScalar() && it->first.Scalar() == key) {
      Reader child(file_, it->second, child_path(key), value_line(it->first, it->second));
      child.folder_ = folder_;
      return child;
    }
  }
  return std::nullopt;
}

bool Reader::has(const std::string& key) const { return find(key).has_value(); }

int Reader::line_of(const std::string& key) const {
  if (node_->IsMap()) {
    for (auto it = node_->begin(); it != node_->end(); ++it) {
      if (it->first.IsScalar() && it->first.Scalar() == key) return line_of_mark(it->first.Mark());
    }
  }
  return line_;
}

Reader Reader::at(const std::string& key) const {
  auto child = find(key);
  if (!child) {
    throw InputError(file_, line_, child_path(key), "missing required key '" + key + "'");
  }
  return *child;
}

Reader Reader::mapping(const std::string& key) const {
  Reader child = at(key);
  child.require_mapping();
  return child;
}

double Reader::as_number(const Range& range) const {
  double v = 0.0;
  if (!node_->IsScalar() || is_quoted(*node_) || !YAML::convert<double>::decode(*node_, v)) {
    fail("expected a number, got " + describe());
  }
  if (!std::isfinite(v)) fail("expected a finite number, got " + node_->Scalar());
  if (!range.contains(v)) fail(fmt(v) + " is out of range: must be " + range.text());
  return v;
}

long long Reader::as_integer(long long lo, long long hi) const {
  long long v = 0;
  if (!node_->IsScalar() || is_quoted(*node_) || !YAML::convert<long long>::decode(*node_, v)) {
    fail("expected an integer, got " + describe());
  }
  if (v < lo || v > hi) {
    fail(std::to_string(v) + " is out of range: must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return v;
}

std::uint64_t Reader::as_uint64() const {
  const std::string s = node_->IsScalar() && !is_quoted(*node_) ? node_->Scalar() : "";
  const bool digits = !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
  if (!digits) fail("expected a non-negative integer, got " + describe());
  std::uint64_t v = 0;
  for (char c : s) {
    const std::uint64_t d = static_cast<std::uint64_t>(c - '0');
    if (v > (std::numeric_limits<std::uint64_t>::max() - d) / 10) fail(s + " does not fit in 64 bits");
    v = v * 10 + d;
  }
  return v;
}

std::string Reader::as_string() const {
  if (!node_->IsScalar()) fail("expected a string, got " + describe());
  return node_->Scalar();
}

Eigen::VectorXd Reader::as_vector(int n, const Range& range) const {
  if (!node_->IsSequence()) fail("expected a list of " + std::to_string(n) + " numbers, got " + describe());
  if (static_cast<int>(node_->size()) != n) {
    fail("expected a list of " + std::to_string(n) + " numbers, got " + std::to_string(node_->size()));
  }
  Eigen::VectorXd v(n);
  const auto items = as_list();
  for (int i = 0; i < n; ++i) v[i] = items[static_cast<size_t>(i)].as_number(range);
  return v;
}

std::vector<Reader> Reader::as_list() const {
  std::vector<Reader> items;
  if (node_->IsNull()) return items;
  if (!node_->IsSequence()) fail("expected a list, got " + describe());
  int i = 0;
  for (auto it = node_->begin(); it != node_->end(); ++it, ++i) {
    const YAML::Node item = *it;
    const int line = line_of_mark(item.Mark()) > 0 ? line_of_mark(item.Mark()) : line_;
    items.push_back(Reader(file_, item, path_ + "[" + std::to_string(i) + "]", line));
    items.back().folder_ = folder_;
  }
  return items;
}

double Reader::number(const std::string& key, double fallback, const Range& range) const {
  const auto child = find(key);
  return child ? child->as_number(range) : fallback;
}

int Reader::integer(const std::string& key, int fallback, long long lo, long long hi) const {
  const auto child = find(key);
  return child ? static_cast<int>(child->as_integer(lo, hi)) : fallback;
}

std::string Reader::string(const std::string& key, const std::string& fallback) const {
  const auto child = find(key);
  return child ? child->as_string() : fallback;
}

bool Reader::boolean(const std::string& key, bool fallback) const {
  const auto child = find(key);
  if (!child) return fallback;
  const std::string v = child->as_string();
  if (v != "true" && v != "false") fail_at(key, "expected true or false, got '" + v + "'");
  return v == "true";
}

}  // namespace yaml
}  // namespace graspcell
