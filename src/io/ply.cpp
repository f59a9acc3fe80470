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

/// The header's lines, numbered from 1, a trailing '\r' dropped.
struct PlyLines {
  std::ifstream& in;
  std::string line;
  int line_no = 0;

  bool next() {
    if (!std::getline(in, line)) return false;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  }
};

/// What the header declares: the body's format and the vertex element.
struct PlyHeader {
  std::string format;
  long long vertex_count = -1;
  bool vertex_first = true;
  std::vector<PlyProperty> props;
};

/// Reads the header lines after "ply" up to and including end_header.
PlyHeader parse_ply_header(const fs::path& file, PlyLines& lines) {
  PlyHeader header;
  bool in_vertex = false;
  bool seen_other_element = false;
  while (true) {
    if (!lines.next()) throw InputError(file, lines.line_no, "", "truncated header (no end_header)");
    const std::string& line = lines.line;
    const int line_no = lines.line_no;
    std::istringstream words(line);
    std::string word;
    words >> word;
    if (word == "end_header") break;
    if (word == "format") {
      words >> header.format;
    } else if (word == "element") {
      std::string name;
      long long count = -1;
      words >> name >> count;
      if (count < 0) throw InputError(file, line_no, "element", "missing or negative element count");
      in_vertex = name == "vertex";
      if (in_vertex) {
        header.vertex_count = count;
        header.vertex_first = !seen_other_element;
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
      header.props.push_back(p);
    } else if (word != "comment" && word != "obj_info" && word != "property" && !word.empty()) {
      throw InputError(file, line_no, word, "unknown header line '" + line + "'");
    }
  }
  return header;
}

/// Rejects a header whose format or vertex element cannot be read; `line_no` is end_header's.
void check_ply_header(const fs::path& file, const PlyHeader& header, int line_no) {
  if (header.format != "binary_little_endian" && header.format != "ascii")
    throw InputError(file, 2, "format",
                     "unsupported PLY format '" + header.format + "' (binary_little_endian or ascii)");
  if (header.vertex_count < 0) throw InputError(file, line_no, "element vertex", "no vertex element");
  if (!header.vertex_first) throw InputError(file, line_no, "element vertex", "the vertex element must come first");
  if (header.vertex_count > static_cast<long long>(Limits::max_image_pixels))
    throw InputError(file, line_no, "element vertex",
                     "too many points (" + std::to_string(header.vertex_count) + ")");
}

/// Where each vertex property sits in a binary record, and which are the coordinates and colours.
struct PlyLayout {
  int ix = -1, iy = -1, iz = -1, ir = -1, ig = -1, ib = -1;
  size_t stride = 0;            ///< bytes per binary vertex record
  std::vector<size_t> offsets;  ///< byte offset of each property in a record

  bool colour() const { return ir >= 0 && ig >= 0 && ib >= 0; }
};

PlyLayout locate_ply_properties(const fs::path& file, const std::vector<PlyProperty>& props, int line_no) {
  PlyLayout layout;
  for (size_t i = 0; i < props.size(); ++i) {
    layout.offsets.push_back(layout.stride);
    layout.stride += static_cast<size_t>(props[i].size);
    const std::string& n = props[i].name;
    const int idx = static_cast<int>(i);
    if (n == "x") layout.ix = idx;
    if (n == "y") layout.iy = idx;
    if (n == "z") layout.iz = idx;
    if (n == "red" || n == "r") layout.ir = idx;
    if (n == "green" || n == "g") layout.ig = idx;
    if (n == "blue" || n == "b") layout.ib = idx;
  }
  if (layout.ix < 0 || layout.iy < 0 || layout.iz < 0)
    throw InputError(file, line_no, "property", "vertex needs x, y and z");
  return layout;
}

/// Reads the next vertex's property values, from the next line (ascii) or the next record (binary).
void read_ply_vertex(const fs::path& file, const PlyHeader& header, const PlyLayout& layout, PlyLines& lines,
                     std::vector<double>& values, std::vector<char>& record) {
  if (header.format == "ascii") {
    if (!lines.next())
      throw InputError(file, lines.line_no, "",
                       "truncated: expected " + std::to_string(header.vertex_count) + " vertices");
    std::istringstream words(lines.line);
    for (auto& value : values)
      if (!(words >> value)) throw InputError(file, lines.line_no, "", "vertex line has too few values");
  } else {
    lines.in.read(record.data(), static_cast<std::streamsize>(layout.stride));
    if (lines.in.gcount() != static_cast<std::streamsize>(layout.stride))
      throw InputError(file, 0, "", "truncated: expected " + std::to_string(header.vertex_count) + " vertices");
    for (size_t i = 0; i < header.props.size(); ++i)
      values[i] = read_binary_value(record.data() + layout.offsets[i], header.props[i].type);
  }
}

/// Reads the vertex_count vertices after the header into a cloud.
PointCloud read_ply_body(const fs::path& file, const PlyHeader& header, const PlyLayout& layout,
                         PlyLines& lines) {
  PointCloud cloud;
  cloud.points_W.reserve(static_cast<size_t>(header.vertex_count));
  std::vector<double> values(header.props.size());
  std::vector<char> record(layout.stride);
  const bool ascii = header.format == "ascii";
  for (long long v = 0; v < header.vertex_count; ++v) {
    read_ply_vertex(file, header, layout, lines, values, record);
    for (int axis : {layout.ix, layout.iy, layout.iz}) {
      const double c = values[static_cast<size_t>(axis)];
      if (!std::isfinite(c) || std::abs(c) > 1e4)
        throw InputError(file, ascii ? lines.line_no : 0, header.props[static_cast<size_t>(axis)].name,
                         "vertex " + std::to_string(v) + " has a non-finite or absurd coordinate");
    }
    cloud.points_W.emplace_back(static_cast<float>(values[static_cast<size_t>(layout.ix)]),
                                static_cast<float>(values[static_cast<size_t>(layout.iy)]),
                                static_cast<float>(values[static_cast<size_t>(layout.iz)]));
    if (layout.colour()) {
      auto to_byte = [](double x) { return static_cast<std::uint8_t>(x > 255.0 ? 255.0 : (x >= 0.0 ? x : 0.0)); };
      cloud.rgb.emplace_back(to_byte(values[static_cast<size_t>(layout.ir)]),
                             to_byte(values[static_cast<size_t>(layout.ig)]),
                             to_byte(values[static_cast<size_t>(layout.ib)]));
    }
  }
  return cloud;
}

}  // namespace

PointCloud read_ply(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file, 0, "", "cannot open file");
  PlyLines lines{in, {}, 0};
  if (!lines.next() || lines.line != "ply")
    throw InputError(file, 1, "", "not a PLY file (first line must be 'ply')");
  const PlyHeader header = parse_ply_header(file, lines);
  check_ply_header(file, header, lines.line_no);
  const PlyLayout layout = locate_ply_properties(file, header.props, lines.line_no);
  return read_ply_body(file, header, layout, lines);
}

}  // namespace graspcell
