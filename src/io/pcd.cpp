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

/// What the header declares; `line_no` is the DATA line's.
struct PcdHeader {
  std::vector<PcdField> fields;
  long long points = -1;
  std::string data;
  int line_no = 0;
};

/// Reads the header lines up to and including DATA.
PcdHeader parse_pcd_header(const fs::path& file, std::ifstream& in) {
  PcdHeader header;
  std::vector<PcdField>& fields = header.fields;
  int& line_no = header.line_no;
  std::string line;
  while (header.data.empty()) {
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
      words >> header.points;
    } else if (key == "DATA") {
      words >> header.data;
      if (header.data != "ascii" && header.data != "binary")
        throw InputError(file, line_no, "DATA", "unsupported PCD data '" + header.data + "' (ascii or binary)");
    } else if (key != "VERSION" && key != "WIDTH" && key != "HEIGHT" && key != "VIEWPOINT") {
      throw InputError(file, line_no, key, "unknown header line '" + line + "'");
    }
  }
  return header;
}

/// Indices of the x, y and z fields in the header's FIELDS.
struct PcdXyz {
  int ix = -1, iy = -1, iz = -1;
};

/// Finds x, y and z and rejects a header whose coordinates or point count cannot be read.
PcdXyz check_pcd_header(const fs::path& file, const PcdHeader& header) {
  const std::vector<PcdField>& fields = header.fields;
  const int line_no = header.line_no;
  PcdXyz xyz;
  for (size_t i = 0; i < fields.size(); ++i) {
    if (fields[i].name == "x") xyz.ix = static_cast<int>(i);
    if (fields[i].name == "y") xyz.iy = static_cast<int>(i);
    if (fields[i].name == "z") xyz.iz = static_cast<int>(i);
  }
  if (xyz.ix < 0 || xyz.iy < 0 || xyz.iz < 0) throw InputError(file, line_no, "FIELDS", "needs fields x, y and z");
  for (int i : {xyz.ix, xyz.iy, xyz.iz})
    if (fields[i].type != 'F' || (fields[i].size != 4 && fields[i].size != 8) || fields[i].count != 1)
      throw InputError(file, line_no, "TYPE", "x, y, z must be F (float) of size 4 or 8, count 1");
  if (header.points < 0) throw InputError(file, line_no, "POINTS", "missing or negative point count");
  if (header.points > static_cast<long long>(Limits::max_image_pixels))
    throw InputError(file, line_no, "POINTS", "too many points (" + std::to_string(header.points) + ")");
  return xyz;
}

/// Adds the point unless a coordinate is missing: PCL marks missing points of organised clouds with NaN.
void keep_finite(PointCloud& cloud, double x, double y, double z) {
  if (std::isfinite(x) && std::isfinite(y) && std::isfinite(z))
    cloud.points_W.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
}

/// Reads DATA ascii: one point a line.
void read_pcd_ascii(const fs::path& file, std::ifstream& in, const PcdHeader& header, const PcdXyz& xyz,
                    PointCloud& cloud) {
  const std::vector<PcdField>& fields = header.fields;
  const long long points = header.points;
  int line_no = header.line_no;
  // Each field contributes `count` numbers per line; x, y, z have count 1.
  std::vector<size_t> column(fields.size());
  size_t columns = 0;
  for (size_t i = 0; i < fields.size(); ++i) {
    column[i] = columns;
    columns += static_cast<size_t>(fields[i].count);
  }
  std::vector<double> values(columns);
  std::string line;
  for (long long p = 0; p < points; ++p) {
    if (!std::getline(in, line)) throw InputError(file, line_no, "", "truncated data: " + std::to_string(p) + " of " + std::to_string(points) + " points");
    ++line_no;
    std::istringstream words(line);
    for (size_t c = 0; c < columns; ++c) {
      std::string w;
      if (!(words >> w)) throw InputError(file, line_no, "", "a point has fewer values than FIELDS/COUNT say");
      values[c] = std::strtod(w.c_str(), nullptr);  // "nan" parses as NaN
    }
    keep_finite(cloud, values[column[xyz.ix]], values[column[xyz.iy]], values[column[xyz.iz]]);
  }
}

/// Reads DATA binary: one packed record a point.
void read_pcd_binary(const fs::path& file, std::ifstream& in, const PcdHeader& header, const PcdXyz& xyz,
                     PointCloud& cloud) {
  const std::vector<PcdField>& fields = header.fields;
  const long long points = header.points;
  std::vector<size_t> offset(fields.size());
  size_t stride = 0;
  for (size_t i = 0; i < fields.size(); ++i) {
    offset[i] = stride;
    stride += static_cast<size_t>(fields[i].size * fields[i].count);
  }
  std::vector<char> record(stride);
  for (long long p = 0; p < points; ++p) {
    if (!in.read(record.data(), static_cast<std::streamsize>(stride)))
      throw InputError(file, header.line_no, "", "truncated binary data: " + std::to_string(p) + " of " + std::to_string(points) + " points");
    keep_finite(cloud, value_at(record.data() + offset[xyz.ix], fields[xyz.ix]),
                value_at(record.data() + offset[xyz.iy], fields[xyz.iy]),
                value_at(record.data() + offset[xyz.iz], fields[xyz.iz]));
  }
}

}  // namespace

PointCloud read_pcd(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file, 0, "", "cannot open file");
  const PcdHeader header = parse_pcd_header(file, in);
  const PcdXyz xyz = check_pcd_header(file, header);
  PointCloud cloud;
  cloud.points_W.reserve(static_cast<size_t>(header.points));
  if (header.data == "ascii")
    read_pcd_ascii(file, in, header, xyz, cloud);
  else
    read_pcd_binary(file, in, header, xyz, cloud);
  return cloud;
}

}  // namespace graspcell
