// PCD point clouds (PCL's format, version 0.7): ASCII and binary data.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/errors.hpp"
#include "io/io.hpp"

namespace graspcell {
namespace fs = std::filesystem;

namespace {

struct PcdField {
  std::string name;
  int size = 4;
  char type = 'F';
  int count = 1;
};

/// Reads one value of `field` (one of its count elements) at `p` as double.
double value_at(const char* p, const PcdField& f) {
  if (f.type == 'F' && f.size == 4) {
    float v;
    std::memcpy(&v, p, 4);
    return v;
  }
  if (f.type == 'F' && f.size == 8) {
    double v;
    std::memcpy(&v, p, 8);
    return v;
  }
  return 0.0;  // not an x/y/z field type we read
}

}  // namespace

PointCloud read_pcd(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file, 0, "", "cannot open file");
  std::vector<PcdField> fields;
  long long points = -1;
  std::string data;
  std::string line;
  int line_no = 0;
  while (data.empty()) {
    if (!std::getline(in, line)) throw InputError(file, line_no, "", "truncated header (no DATA line)");
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key.empty() || key[0] == '#') continue;
    if (key == "FIELDS") {
      std::string name;
      while (words >> name) fields.push_back(PcdField{name});
    } else if (key == "SIZE" || key == "TYPE" || key == "COUNT") {
      for (PcdField& f : fields) {
        std::string v;
        if (!(words >> v)) throw InputError(file, line_no, key, "fewer entries than FIELDS");
        if (key == "SIZE") f.size = std::atoi(v.c_str());
        if (key == "TYPE") f.type = v.empty() ? '?' : v[0];
        if (key == "COUNT") f.count = std::atoi(v.c_str());
        if (f.size <= 0 || f.size > 8 || f.count <= 0) throw InputError(file, line_no, key, "bad entry '" + v + "'");
      }
    } else if (key == "POINTS") {
      words >> points;
    } else if (key == "DATA") {
      words >> data;
      if (data != "ascii" && data != "binary")
        throw InputError(file, line_no, "DATA", "unsupported PCD data '" + data + "' (ascii or binary)");
    } else if (key != "VERSION" && key != "WIDTH" && key != "HEIGHT" && key != "VIEWPOINT") {
      throw InputError(file, line_no, key, "unknown header line '" + line + "'");
    }
  }
  int ix = -1, iy = -1, iz = -1;
  for (size_t i = 0; i < fields.size(); ++i) {
    if (fields[i].name == "x") ix = static_cast<int>(i);
    if (fields[i].name == "y") iy = static_cast<int>(i);
    if (fields[i].name == "z") iz = static_cast<int>(i);
  }
  if (ix < 0 || iy < 0 || iz < 0) throw InputError(file, line_no, "FIELDS", "needs fields x, y and z");
  for (int i : {ix, iy, iz})
    if (fields[i].type != 'F' || (fields[i].size != 4 && fields[i].size != 8) || fields[i].count != 1)
      throw InputError(file, line_no, "TYPE", "x, y, z must be F (float) of size 4 or 8, count 1");
  if (points < 0) throw InputError(file, line_no, "POINTS", "missing or negative point count");
  if (points > static_cast<long long>(Limits::max_image_pixels))
    throw InputError(file, line_no, "POINTS", "too many points (" + std::to_string(points) + ")");

  PointCloud cloud;
  cloud.points_W.reserve(static_cast<size_t>(points));
  const auto keep = [&](double x, double y, double z) {
    // PCL marks missing points of organised clouds with NaN.
    if (std::isfinite(x) && std::isfinite(y) && std::isfinite(z))
      cloud.points_W.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
  };
  if (data == "ascii") {
    // Each field contributes `count` numbers per line; x, y, z have count 1.
    std::vector<size_t> column(fields.size());
    size_t columns = 0;
    for (size_t i = 0; i < fields.size(); ++i) {
      column[i] = columns;
      columns += static_cast<size_t>(fields[i].count);
    }
    std::vector<double> values(columns);
    for (long long p = 0; p < points; ++p) {
      if (!std::getline(in, line)) throw InputError(file, line_no, "", "truncated data: " + std::to_string(p) + " of " + std::to_string(points) + " points");
      ++line_no;
      std::istringstream words(line);
      for (size_t c = 0; c < columns; ++c) {
        std::string w;
        if (!(words >> w)) throw InputError(file, line_no, "", "a point has fewer values than FIELDS/COUNT say");
        values[c] = std::strtod(w.c_str(), nullptr);  // "nan" parses as NaN
      }
      keep(values[column[ix]], values[column[iy]], values[column[iz]]);
    }
    return cloud;
  }
  std::vector<size_t> offset(fields.size());
  size_t stride = 0;
  for (size_t i = 0; i < fields.size(); ++i) {
    offset[i] = stride;
    stride += static_cast<size_t>(fields[i].size * fields[i].count);
  }
  std::vector<char> record(stride);
  for (long long p = 0; p < points; ++p) {
    if (!in.read(record.data(), static_cast<std::streamsize>(stride)))
      throw InputError(file, line_no, "", "truncated binary data: " + std::to_string(p) + " of " + std::to_string(points) + " points");
    keep(value_at(record.data() + offset[ix], fields[ix]), value_at(record.data() + offset[iy], fields[iy]),
         value_at(record.data() + offset[iz], fields[iz]));
  }
  return cloud;
}

}  // namespace graspcell
