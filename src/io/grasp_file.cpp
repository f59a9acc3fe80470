#include "io/grasp_file.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>

#include <nlohmann/json.hpp>

#include "core/errors.hpp"
#include "io/io.hpp"

namespace graspcell {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

std::vector<std::string> split_commas(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) return fields;
    start = comma + 1;
  }
}

const std::array<const char*, 15> kColumns = {"gripper", "px", "py", "pz", "qx", "qy", "qz", "qw",
                                              "ax",      "ay", "az", "bx", "by", "bz", "width"};

/// The header line's columns and which orientation form they give.
struct CsvHeader {
  std::map<std::string, std::size_t> column;  ///< name -> field index
  std::size_t n_fields = 0;
  bool quaternion = false;  ///< qx,qy,qz,qw; else ax,ay,az,bx,by,bz
};

/// Reads the header line's column names (line `line_no`) and checks they describe a grasp.
CsvHeader parse_csv_header(const fs::path& file, int line_no, const std::vector<std::string>& fields) {
  CsvHeader header;
  std::map<std::string, std::size_t>& column = header.column;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const std::string& name = fields[i];
    if (std::find(kColumns.begin(), kColumns.end(), name) == kColumns.end()) {
      throw InputError(file, line_no, name,
                       "unknown column (known: gripper, px, py, pz, qx, qy, qz, qw, ax, ay, az, bx, by, bz, "
                       "width)");
    }
    if (!column.emplace(name, i).second) throw InputError(file, line_no, name, "column named twice");
  }
  auto has_all = [&](std::initializer_list<const char*> names) {
    return std::all_of(names.begin(), names.end(), [&](const char* n) { return column.count(n) > 0; });
  };
  auto has_any = [&](std::initializer_list<const char*> names) {
    return std::any_of(names.begin(), names.end(), [&](const char* n) { return column.count(n) > 0; });
  };
  for (const char* name : {"px", "py", "pz", "width"}) {
    if (column.count(name) == 0) throw InputError(file, line_no, name, "required column missing from the header");
  }
  const bool q_any = has_any({"qx", "qy", "qz", "qw"});
  const bool axes_any = has_any({"ax", "ay", "az", "bx", "by", "bz"});
  if (q_any == axes_any) {
    throw InputError(file, line_no, q_any ? "ax" : "qx",
                     "give the orientation either as qx,qy,qz,qw or as ax,ay,az,bx,by,bz, not both or neither");
  }
  header.quaternion = q_any;
  if (header.quaternion && !has_all({"qx", "qy", "qz", "qw"}))
    throw InputError(file, line_no, "qx", "the quaternion needs all of qx, qy, qz, qw");
  if (!header.quaternion && !has_all({"ax", "ay", "az", "bx", "by", "bz"}))
    throw InputError(file, line_no, "ax", "the axes need all of ax, ay, az, bx, by, bz");
  header.n_fields = fields.size();
  return header;
}

/// Reads one grasp row (line `line_no`) under `header`.
GraspEntry parse_csv_row(const fs::path& file, int line_no, const std::vector<std::string>& fields,
                         const CsvHeader& header, const std::string& default_gripper) {
  const std::map<std::string, std::size_t>& column = header.column;
  if (fields.size() != header.n_fields) {
    throw InputError(file, line_no, "",
                     std::to_string(fields.size()) + " fields, the header has " + std::to_string(header.n_fields));
  }
  auto number = [&](const char* name) {
    const std::string& text = fields[column.at(name)];
    double v = 0.0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (text.empty() || ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v)) {
      throw InputError(file, line_no, name, "expected a finite number, got '" + text + "'");
    }
    return v;
  };
  auto vec3 = [&](const char* x, const char* y, const char* z) {
    return Eigen::Vector3d(number(x), number(y), number(z));
  };
  GraspEntry e;
  e.line = line_no;
  const auto g = column.find("gripper");
  e.gripper = g == column.end() || fields[g->second].empty() ? default_gripper : fields[g->second];
  const Eigen::Vector3d p = vec3("px", "py", "pz");
  if (header.quaternion) {
    const Eigen::Vector4d q(number("qx"), number("qy"), number("qz"), number("qw"));
    if (q.norm() < 1e-9) throw InputError(file, line_no, "qx", "zero quaternion");
    e.X_WG.linear() = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized().toRotationMatrix();
    e.X_WG.translation() = p;
  } else {
    const Eigen::Vector3d a = vec3("ax", "ay", "az");
    const Eigen::Vector3d b = vec3("bx", "by", "bz");
    const std::optional<Eigen::Isometry3d> X = pose_from_axes(p, a, b);
    if (!X) {
      throw InputError(file, line_no, a.norm() < 1e-9 ? "ax" : "bx",
                       "degenerate axes: the approach must be non-zero and the closing direction not parallel to it");
    }
    e.X_WG = *X;
  }
  e.width = number("width");
  if (e.width < 0.0) throw InputError(file, line_no, "width", "must be >= 0 (m)");
  return e;
}

std::vector<GraspEntry> read_csv(const fs::path& file, const std::string& default_gripper, std::optional<int> top) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file, 0, "", "cannot open file");
  std::string raw;
  int line_no = 0;
  std::optional<CsvHeader> header;
  std::vector<GraspEntry> entries;
  while (std::getline(in, raw)) {
    ++line_no;
    const std::string line = trim(raw);
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> fields = split_commas(line);
    if (!header)
      header = parse_csv_header(file, line_no, fields);
    else
      entries.push_back(parse_csv_row(file, line_no, fields, *header, default_gripper));
  }
  if (!header) throw InputError(file, line_no, "", "no header line (column names)");
  // Every row is checked, then the first `top` kept.
  if (top && static_cast<int>(entries.size()) > *top) entries.resize(static_cast<std::size_t>(*top));
  return entries;
}

std::vector<GraspEntry> read_grasps_json(const fs::path& file, std::optional<int> top) {
  const json j = read_json(file);
  if (!j.is_object() || !j.contains("candidates") || !j["candidates"].is_array())
    throw InputError(file, 0, "candidates", "expected graspcell's grasps.json with a candidates list");
  std::vector<std::pair<double, GraspEntry>> ranked;
  const json& candidates = j["candidates"];
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const json& c = candidates[i];
    const std::string key = "candidates[" + std::to_string(i) + "]";
    if (!c.is_object()) throw InputError(file, 0, key, "expected an object");
    if (c.contains("eliminated") && !c["eliminated"].is_null()) continue;
    auto field = [&](const char* name) -> const json& {
      if (!c.contains(name)) throw InputError(file, 0, key + "." + name, "missing");
      return c[name];
    };
    auto number = [&](const json& v, const std::string& k) {
      if (!v.is_number()) throw InputError(file, 0, k, "expected a number");
      return v.get<double>();
    };
    auto numbers = [&](const json& v, std::size_t n, const std::string& k) {
      if (!v.is_array() || v.size() != n) throw InputError(file, 0, k, "expected " + std::to_string(n) + " numbers");
      std::vector<double> out;
      for (std::size_t m = 0; m < n; ++m) out.push_back(number(v[m], k));
      return out;
    };
    GraspEntry e;
    const json& id = field("id");
    if (!id.is_number_integer()) throw InputError(file, 0, key + ".id", "expected an integer");
    e.id = id.get<int>();
    const json& gripper = field("gripper");
    if (!gripper.is_string()) throw InputError(file, 0, key + ".gripper", "expected a gripper name");
    e.gripper = gripper.get<std::string>();
    const json& pose = field("pose");
    if (!pose.is_object() || !pose.contains("position") || !pose.contains("orientation"))
      throw InputError(file, 0, key + ".pose", "expected {position, orientation}");
    const std::vector<double> p = numbers(pose["position"], 3, key + ".pose.position");
    const std::vector<double> q = numbers(pose["orientation"], 4, key + ".pose.orientation");
    const Eigen::Quaterniond quat(q[3], q[0], q[1], q[2]);
    if (quat.norm() < 1e-9) throw InputError(file, 0, key + ".pose.orientation", "zero quaternion");
    e.X_WG.linear() = quat.normalized().toRotationMatrix();
    e.X_WG.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
    e.width = number(field("opening"), key + ".opening");
    const double score = number(field("score"), key + ".score");
    ranked.emplace_back(score, std::move(e));
  }
  std::stable_sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first > b.first : *a.second.id < *b.second.id;
  });
  std::vector<GraspEntry> entries;
  for (auto& r : ranked) {
    if (top && static_cast<int>(entries.size()) >= *top) break;
    entries.push_back(std::move(r.second));
  }
  return entries;
}

}  // namespace

std::optional<Eigen::Isometry3d> pose_from_axes(const Eigen::Vector3d& p_WG, const Eigen::Vector3d& approach,
                                                const Eigen::Vector3d& closing) {
  const double a_norm = approach.norm();
  if (!(a_norm > 1e-9)) return std::nullopt;
  const Eigen::Vector3d z = approach / a_norm;
  const Eigen::Vector3d y_raw = closing - closing.dot(z) * z;
  // Parallel (or zero) closing directions leave no usable y component.
  if (!(y_raw.norm() > 1e-6 * std::max(closing.norm(), 1e-300)) || !(closing.norm() > 1e-9)) return std::nullopt;
  const Eigen::Vector3d y = y_raw.normalized();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().col(0) = y.cross(z);
  X.linear().col(1) = y;
  X.linear().col(2) = z;
  X.translation() = p_WG;
  return X;
}

std::vector<GraspEntry> read_grasp_file(const fs::path& file, const std::string& default_gripper,
                                        std::optional<int> top) {
  if (!fs::is_regular_file(file)) throw InputError(file, 0, "", "no such file");
  if (top && *top < 1) throw InputError(file, 0, "--top", "must be >= 1");
  if (file.extension() == ".json") return read_grasps_json(file, top);
  return read_csv(file, default_gripper, top);
}

}  // namespace graspcell
