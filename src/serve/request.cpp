#include "serve/request.hpp"

#include <cstdint>
#include <map>

namespace graspcell {

namespace {

/// The fields of POST /v1/plan, and whether each is required.
const std::map<std::string, bool> kPlanFields = {{"left", true},      {"right", true},    {"camera", true},
                                                 {"weights", false},  {"grippers", false}, {"top_k", false}};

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

PlanRequest decode_plan_request(const std::vector<FormPart>& parts, const RequestLimits& limits) {
  std::map<std::string, const FormPart*> by_name;
  for (const FormPart& part : parts) {
    if (kPlanFields.count(part.name) == 0)
      throw InputError(part.filename, 0, part.name,
                       "unknown field (expected left, right, camera, weights, grippers, top_k)");
    if (!by_name.emplace(part.name, &part).second) throw InputError(part.filename, 0, part.name, "given twice");
  }
  for (const auto& [name, required] : kPlanFields) {
    const auto found = by_name.find(name);
    if (required && found == by_name.end()) throw InputError("", 0, name, "missing (a required field)");
    if (found != by_name.end() && found->second->content.empty())
      throw InputError(found->second->filename, 0, name, "empty");
  }
  PlanRequest request;
  const PngSize left = checked_image(*by_name.at("left"), limits);
  const PngSize right = checked_image(*by_name.at("right"), limits);
  if (left.width != right.width || left.height != right.height)
    throw InputError(by_name.at("right")->filename, 0, "right",
                     "size " + std::to_string(right.width) + "x" + std::to_string(right.height) +
                         " differs from the left image's " + std::to_string(left.width) + "x" +
                         std::to_string(left.height));
  request.width = left.width;
  request.height = left.height;
  request.left_png = by_name.at("left")->content;
  request.right_png = by_name.at("right")->content;
  const auto shown = [](const FormPart& part) { return part.filename.empty() ? part.name : part.filename; };
  request.camera_yaml = by_name.at("camera")->content;
  request.camera_name = shown(*by_name.at("camera"));
  if (by_name.count("weights")) {
    request.weights_yaml = by_name.at("weights")->content;
    request.weights_name = shown(*by_name.at("weights"));
  }
  if (by_name.count("grippers")) request.grippers = gripper_names(*by_name.at("grippers"));
  if (by_name.count("top_k")) request.top_k = top_k(*by_name.at("top_k"), limits);
  return request;
}

}  // namespace graspcell
