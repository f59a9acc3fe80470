#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/errors.hpp"
#include "io/io.hpp"

namespace graspcell {
namespace fs = std::filesystem;

void write_ply(const fs::path& target, const PointCloud& cloud) {
  const bool colour = cloud.rgb.size() == cloud.points_W.size() && !cloud.rgb.empty();
  write_atomically(target, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out << "ply\nformat binary_little_endian 1.0\ncomment graspcell point cloud, world frame, metres\n"
        << "element vertex " << cloud.points_W.size() << "\n"
        << "property float x\nproperty float y\nproperty float z\n";
    if (colour) out << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
    out << "end_header\n";
    std::vector<char> record(12 + (colour ? 3 : 0));
    for (size_t i = 0; i < cloud.points_W.size(); ++i) {
      std::memcpy(record.data(), cloud.points_W[i].data(), 12);
      if (colour) std::memcpy(record.data() + 12, cloud.rgb[i].data(), 3);
      out.write(record.data(), static_cast<std::streamsize>(record.size()));
    }
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  });
}

namespace {

struct PlyProperty {
  std::string name;
  std::string type;
  int size = 0;
};

int type_size(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

double read_binary_value(const char* p, const std::string& t) {
  if (t == "float" || t == "float32") { float v; std::memcpy(&v, p, 4); return v; }
  if (t == "double" || t == "float64") { double v; std::memcpy(&v, p, 8); return v; }
  if (t == "uchar" || t == "uint8") return static_cast<unsigned char>(*p);
  if (t == "char" || t == "int8") return static_cast<signed char>(*p);
  if (t == "short" || t == "int16") { std::int16_t v; std::memcpy(&v, p, 2); return v; }
  if (t == "ushort" || t == "uint16") { std::uint16_t v; std::memcpy(&v, p, 2); return v; }
  if (t == "int" || t == "int32") { std::int32_t v; std::memcpy(&v, p, 4); return v; }
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

}  // namespace

PointCloud read_ply(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file, 0, "", "cannot open file");
  std::string line;
  int line_no = 0;
  auto next_line = [&]() -> bool {
    if (!std::getline(in, line)) return false;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  };
  if (!next_line() || line != "ply") throw InputError(file, 1, "", "not a PLY file (first line must be 'ply')");
  std::string format;
  long long vertex_count = -1;
  bool in_vertex = false;
  bool vertex_first = true;
  bool seen_other_element = false;
  std::vector<PlyProperty> props;
  while (true) {
    if (!next_line()) throw InputError(file, line_no, "", "truncated header (no end_header)");
    std::istringstream words(line);
    std::string word;
    words >> word;
    if (word == "end_header") break;
    if (word == "format") {
      words >> format;
    } else if (word == "element") {
      std::string name;
      long long count = -1;
      words >> name >> count;
      if (count < 0) throw InputError(file, line_no, "element", "missing or negative element count");
      in_vertex = name == "vertex";
      if (in_vertex) {
        vertex_count = count;
        vertex_first = !seen_other_element;
      } else {
        seen_other_element = true;
      }
    } else if (word == "property" && in_vertex) {
      PlyProperty p;
      words >> p.type;
      if (p.type == "list") throw InputError(file, line_no, "property", "list properties on vertices are not supported");
      words >> p.name;
      p.size = type_size(p.type);
      if (p.size == 0) throw InputError(file, line_no, "property", "unknown property type '" + p.type + "'");
      props.push_back(p);
    } else if (word != "comment" && word != "obj_info" && word != "property" && !word.empty()) {
      throw InputError(file, line_no, word, "unknown header line '" + line + "'");
    }
  }
  if (format != "binary_little_endian" && format != "ascii")
    throw InputError(file, 2, "format", "unsupported PLY format '" + format + "' (binary_little_endian or ascii)");
  if (vertex_count < 0) throw InputError(file, line_no, "element vertex", "no vertex element");
  if (!vertex_first) throw InputError(file, line_no, "element vertex", "the vertex element must come first");
  if (vertex_count > static_cast<long long>(Limits::max_image_pixels))
    throw InputError(file, line_no, "element vertex", "too many points (" + std::to_string(vertex_count) + ")");
  int ix = -1, iy = -1, iz = -1, ir = -1, ig = -1, ib = -1;
  size_t stride = 0;
  std::vector<size_t> offsets;
  for (size_t i = 0; i < props.size(); ++i) {
    offsets.push_back(stride);
    stride += static_cast<size_t>(props[i].size);
    const std::string& n = props[i].name;
    const int idx = static_cast<int>(i);
    if (n == "x") ix = idx;
    if (n == "y") iy = idx;
    if (n == "z") iz = idx;
    if (n == "red" || n == "r") ir = idx;
    if (n == "green" || n == "g") ig = idx;
    if (n == "blue" || n == "b") ib = idx;
  }
  if (ix < 0 || iy < 0 || iz < 0) throw InputError(file, line_no, "property", "vertex needs x, y and z");
  const bool colour = ir >= 0 && ig >= 0 && ib >= 0;
  PointCloud cloud;
  cloud.points_W.reserve(static_cast<size_t>(vertex_count));
  std::vector<double> values(props.size());
  std::vector<char> record(stride);
  for (long long v = 0; v < vertex_count; ++v) {
    if (format == "ascii") {
      if (!next_line()) throw InputError(file, line_no, "", "truncated: expected " + std::to_string(vertex_count) + " vertices");
      std::istringstream words(line);
      for (auto& value : values)
        if (!(words >> value)) throw InputError(file, line_no, "", "vertex line has too few values");
    } else {
      in.read(record.data(), static_cast<std::streamsize>(stride));
      if (in.gcount() != static_cast<std::streamsize>(stride))
        throw InputError(file, 0, "", "truncated: expected " + std::to_string(vertex_count) + " vertices");
      for (size_t i = 0; i < props.size(); ++i) values[i] = read_binary_value(record.data() + offsets[i], props[i].type);
    }
    for (int axis : {ix, iy, iz}) {
      const double c = values[static_cast<size_t>(axis)];
      if (!std::isfinite(c) || std::abs(c) > 1e4)
        throw InputError(file, format == "ascii" ? line_no : 0, props[static_cast<size_t>(axis)].name,
                         "vertex " + std::to_string(v) + " has a non-finite or absurd coordinate");
    }
    cloud.points_W.emplace_back(static_cast<float>(values[static_cast<size_t>(ix)]),
                                static_cast<float>(values[static_cast<size_t>(iy)]),
                                static_cast<float>(values[static_cast<size_t>(iz)]));
    if (colour) {
      auto to_byte = [](double x) { return static_cast<std::uint8_t>(x > 255.0 ? 255.0 : (x >= 0.0 ? x : 0.0)); };
      cloud.rgb.emplace_back(to_byte(values[static_cast<size_t>(ir)]), to_byte(values[static_cast<size_t>(ig)]),
                             to_byte(values[static_cast<size_t>(ib)]));
    }
  }
  return cloud;
}

}  // namespace graspcell
