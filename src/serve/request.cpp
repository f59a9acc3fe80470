#include "serve/request.hpp"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <functional>
#include <map>
#include <string_view>
#include <utility>

namespace graspcell {

namespace {

/// The fields of POST /v1/plan and of POST /v1/execute.
const std::vector<std::string> kPlanFields = {"left", "right", "camera", "cloud", "weights", "grippers", "top_k"};
const std::vector<std::string> kExecuteFields = {"scene", "grasps", "top", "experiment"};

/// The parts by name: each one of `fields`, given once and not empty.
std::map<std::string, FormPart*> parts_by_name(std::vector<FormPart>& parts, const std::vector<std::string>& fields) {
  std::string expected;
  for (const std::string& f : fields) expected += (expected.empty() ? "" : ", ") + f;
  std::map<std::string, FormPart*> by_name;
  for (FormPart& part : parts) {
    if (std::find(fields.begin(), fields.end(), part.name) == fields.end())
      throw InputError(part.filename, 0, part.name, "unknown field (expected " + expected + ")");
    if (!by_name.emplace(part.name, &part).second) throw InputError(part.filename, 0, part.name, "given twice");
    if (part.content.empty()) throw InputError(part.filename, 0, part.name, "empty");
  }
  return by_name;
}

std::uint32_t big_endian_u32(const std::string& bytes, std::size_t at) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
  return v;
}

/// "a,b,c" -> {"a", "b", "c"}: names without surrounding spaces, none empty, none twice.
std::vector<std::string> gripper_names(const FormPart& part) {
  std::vector<std::string> names;
  std::size_t start = 0;
  while (start <= part.content.size()) {
    std::size_t end = part.content.find(',', start);
    if (end == std::string::npos) end = part.content.size();
    const std::string raw = part.content.substr(start, end - start);
    const std::size_t first = raw.find_first_not_of(" \t\r\n");
    if (first == std::string::npos) throw InputError(part.filename, 0, part.name, "an empty gripper name");
    const std::string name = raw.substr(first, raw.find_last_not_of(" \t\r\n") - first + 1);
    for (const std::string& n : names)
      if (n == name) throw InputError(part.filename, 0, part.name, "gripper '" + name + "' is named twice");
    names.push_back(name);
    start = end + 1;
  }
  return names;
}

int top_k(const FormPart& part, const RequestLimits& limits) {
  const std::string& text = part.content;
  const std::string message = "expected an integer in [1, " + std::to_string(limits.max_top_k) + "]";
  if (text.empty() || text.size() > 9) throw InputError(part.filename, 0, part.name, message);
  long value = 0;
  for (char c : text) {
    if (c < '0' || c > '9') throw InputError(part.filename, 0, part.name, message);
    value = value * 10 + (c - '0');
  }
  if (value < 1 || value > limits.max_top_k) throw InputError(part.filename, 0, part.name, message);
  return static_cast<int>(value);
}

/// The part's PNG size, checked against the pixel limit.
PngSize checked_image(const FormPart& part, const RequestLimits& limits) {
  PngSize size;
  try {
    size = png_size(part.content, part.name);
  } catch (const InputError& e) {
    throw InputError(part.filename, 0, part.name, e.message());
  }
  if (static_cast<long>(size.width) * size.height > limits.max_image_pixels)
    throw RequestTooLarge(part.filename, 0, part.name,
                          std::to_string(size.width) + "x" + std::to_string(size.height) + " image, over the limit of " +
                              std::to_string(limits.max_image_pixels) + " pixels");
  return size;
}

/// The part as a file, its bytes moved out.
RequestFile file_of(FormPart& part) {
  return {std::move(part.content), part.filename.empty() ? part.name : part.filename};
}

/// The pair's images checked and moved out of their parts.
StereoPairFiles stereo_pair(FormPart& left_part, FormPart& right_part, FormPart& camera, const RequestLimits& limits) {
  const PngSize left = checked_image(left_part, limits);
  const PngSize right = checked_image(right_part, limits);
  if (left.width != right.width || left.height != right.height)
    throw InputError(right_part.filename, 0, "right",
                     "size " + std::to_string(right.width) + "x" + std::to_string(right.height) +
                         " differs from the left image's " + std::to_string(left.width) + "x" +
                         std::to_string(left.height));
  return {std::move(left_part.content), std::move(right_part.content), file_of(camera), left.width, left.height};
}

/// True if the part's file is named *.`first`, false if *.`second` (any case); else InputError.
bool named_first(const FormPart& part, const std::string& first, const std::string& second) {
  const std::size_t dot = part.filename.rfind('.');
  std::string ext = dot == std::string::npos ? "" : part.filename.substr(dot + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext != first && ext != second)
    throw InputError(part.filename, 0, part.name, "expected a file named *." + first + " or *." + second);
  return ext == first;
}

/// The `experiment` part's path: relative, ending .yaml, without `..` or empty components.
std::string experiment_path(const FormPart& part) {
  const std::string& path = part.content;
  const std::string message = "expected an experiment file under the server's scenes/experiments/, e.g. smoke.yaml";
  const bool yaml = path.size() > 5 && path.compare(path.size() - 5, 5, ".yaml") == 0;
  if (!yaml || path.front() == '/' || path.find('\0') != std::string::npos)
    throw InputError(part.filename, 0, part.name, message);
  for (std::size_t start = 0; start <= path.size();) {
    std::size_t end = path.find('/', start);
    if (end == std::string::npos) end = path.size();
    const std::string component = path.substr(start, end - start);
    if (component.empty() || component == "." || component == "..")
      throw InputError(part.filename, 0, part.name, message);
    start = end + 1;
  }
  return path;
}

}  // namespace

PngSize png_size(const std::string& bytes, const std::string& field) {
  static const char kSignature[] = "\x89PNG\r\n\x1a\n";
  // Signature (8), IHDR length (4) and type (4), width (4), height (4).
  if (bytes.size() < 24 || bytes.compare(0, 8, kSignature, 8) != 0 || bytes.compare(12, 4, "IHDR") != 0)
    throw InputError("", 0, field, "not a PNG image");
  const std::uint32_t width = big_endian_u32(bytes, 16), height = big_endian_u32(bytes, 20);
  // PNG allows 2^31 - 1 per side; zero is invalid.
  if (width == 0 || height == 0 || width > 0x7fffffffu || height > 0x7fffffffu)
    throw InputError("", 0, field, "a PNG header with an invalid size");
  return {static_cast<int>(width), static_cast<int>(height)};
}

PlanRequest decode_plan_request(std::vector<FormPart> parts, const RequestLimits& limits) {
  const auto by_name = parts_by_name(parts, kPlanFields);
  const auto has = [&](const char* name) { return by_name.count(name) > 0; };
  PlanRequest request;
  if (has("cloud")) {
    for (const char* name : {"left", "right", "camera"})
      if (has(name)) throw InputError("", 0, name, "give a stereo pair (left, right, camera) or a cloud, not both");
    request.cloud_is_ply = named_first(*by_name.at("cloud"), "ply", "pcd");
    request.cloud = file_of(*by_name.at("cloud"));
  } else {
    for (const char* name : {"left", "right", "camera"})
      if (!has(name)) throw InputError("", 0, name, "missing (a stereo pair needs left, right and camera; or give cloud)");
    request.pair = stereo_pair(*by_name.at("left"), *by_name.at("right"), *by_name.at("camera"), limits);
  }
  if (has("weights")) request.weights = file_of(*by_name.at("weights"));
  if (has("grippers")) request.grippers = gripper_names(*by_name.at("grippers"));
  if (has("top_k")) request.top_k = top_k(*by_name.at("top_k"), limits);
  return request;
}

ExecuteRequest decode_execute_request(std::vector<FormPart> parts, const RequestLimits& limits) {
  const auto by_name = parts_by_name(parts, kExecuteFields);
  for (const char* name : {"scene", "grasps"})
    if (by_name.count(name) == 0) throw InputError("", 0, name, "missing (execute needs scene and grasps)");
  ExecuteRequest request;
  request.grasps_are_json = named_first(*by_name.at("grasps"), "json", "csv");
  if (by_name.count("experiment") > 0)
    request.experiment = ExperimentScene{experiment_path(*by_name.at("experiment")), by_name.at("scene")->content};
  else
    request.scene = file_of(*by_name.at("scene"));
  request.grasps = file_of(*by_name.at("grasps"));
  if (by_name.count("top") > 0) request.top = top_k(*by_name.at("top"), limits);
  return request;
}

namespace {

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
         });
}

std::string_view trimmed(std::string_view s) {
  const std::size_t first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

/// The parameters of a header value `type; key=value; key="quoted value"`
/// after its first item, keys lower-cased; a quoted value may escape with a
/// backslash. False if a parameter is malformed.
bool header_parameters(std::string_view value, std::map<std::string, std::string>& params) {
  std::size_t i = value.find(';');
  while (i != std::string_view::npos && i < value.size()) {
    ++i;  // past ';'
    while (i < value.size() && (value[i] == ' ' || value[i] == '\t')) ++i;
    if (i == value.size()) break;
    const std::size_t eq = value.find('=', i);
    if (eq == std::string_view::npos) return false;
    std::string key(trimmed(value.substr(i, eq - i)));
    if (key.empty()) return false;
    std::transform(key.begin(), key.end(), key.begin(), [](unsigned char c) { return std::tolower(c); });
    i = eq + 1;
    while (i < value.size() && (value[i] == ' ' || value[i] == '\t')) ++i;
    std::string text;
    if (i < value.size() && value[i] == '"') {
      for (++i;; ++i) {
        if (i >= value.size()) return false;  // unterminated
        if (value[i] == '"') break;
        if (value[i] == '\\' && i + 1 < value.size()) ++i;
        text += value[i];
      }
      i = value.find(';', i + 1);
    } else {
      const std::size_t end = value.find(';', i);
      text = std::string(trimmed(value.substr(i, end == std::string_view::npos ? std::string_view::npos : end - i)));
      i = end;
    }
    params[key] = std::move(text);
  }
  return true;
}

[[noreturn]] void malformed(const std::string& message) { throw InputError("", 0, "body", message); }

}  // namespace

std::optional<std::string> form_data_boundary(const std::string& content_type) {
  const std::string_view type = trimmed(std::string_view(content_type).substr(0, content_type.find(';')));
  if (!iequals(type, "multipart/form-data")) return std::nullopt;
  std::map<std::string, std::string> params;
  if (!header_parameters(content_type, params)) return std::nullopt;
  const auto b = params.find("boundary");
  if (b == params.end() || b->second.empty() || b->second.size() > 70) return std::nullopt;
  return b->second;
}

std::vector<FormPart> parse_form_data(const std::string& body, const std::string& boundary, int max_parts) {
  const std::string_view all(body);
  const std::string dash = "--" + boundary;
  const std::string delimiter = "\r\n" + dash;
  const std::boyer_moore_horspool_searcher<std::string::const_iterator> next_delimiter(delimiter.begin(),
                                                                                        delimiter.end());
  // The first boundary opens the body, or ends a preamble.
  std::size_t pos = 0;
  if (all.substr(0, dash.size()) == dash) {
    pos = dash.size();
  } else {
    const auto found = std::search(body.begin(), body.end(), next_delimiter);
    if (found == body.end()) malformed("no boundary '" + boundary + "' in the multipart/form-data body");
    pos = static_cast<std::size_t>(found - body.begin()) + delimiter.size();
  }
  std::vector<FormPart> parts;
  for (;;) {
    // After a boundary: "--" closes the body; else padding, CRLF, a part.
    if (all.substr(pos, 2) == "--") return parts;
    while (pos < all.size() && (all[pos] == ' ' || all[pos] == '\t')) ++pos;
    if (all.substr(pos, 2) != "\r\n") malformed("a boundary line does not end in CRLF");
    pos += 2;
    if (static_cast<int>(parts.size()) == max_parts)
      malformed("more than " + std::to_string(max_parts) + " parts in the multipart/form-data body");
    const std::size_t headers_end = all.substr(pos, 2) == "\r\n" ? pos : all.find("\r\n\r\n", pos);
    // Messages name the part by its place in the body, from 1.
    const std::string part_label = "part " + std::to_string(parts.size() + 1);
    if (headers_end == std::string_view::npos) malformed(part_label + " has no end of its headers");
    FormPart part;
    bool disposition = false;
    for (std::size_t line = pos; line < headers_end;) {
      std::size_t eol = all.find("\r\n", line);
      if (eol == std::string_view::npos || eol > headers_end) eol = headers_end;
      const std::string_view header = all.substr(line, eol - line);
      const std::size_t colon = header.find(':');
      if (colon == std::string_view::npos) malformed(part_label + " has a header line without ':'");
      if (iequals(trimmed(header.substr(0, colon)), "Content-Disposition")) {
        const std::string value(trimmed(header.substr(colon + 1)));
        std::map<std::string, std::string> params;
        if (!iequals(trimmed(std::string_view(value).substr(0, value.find(';'))), "form-data") ||
            !header_parameters(value, params) || params.count("name") == 0)
          malformed(part_label + ": expected Content-Disposition: form-data; name=\"...\"");
        part.name = params["name"];
        if (params.count("filename") > 0) part.filename = params["filename"];
        disposition = true;
      }
      line = eol + 2;
    }
    if (!disposition) malformed(part_label + " has no Content-Disposition header");
    const std::size_t content = headers_end + (headers_end == pos ? 2 : 4);
    const auto found = std::search(body.begin() + static_cast<std::ptrdiff_t>(std::min(content, body.size())),
                                   body.end(), next_delimiter);
    if (found == body.end()) malformed("the multipart/form-data body has no closing boundary");
    const auto end = static_cast<std::size_t>(found - body.begin());
    part.content.assign(body, content, end - content);
    parts.push_back(std::move(part));
    pos = end + delimiter.size();
  }
}

}  // namespace graspcell
