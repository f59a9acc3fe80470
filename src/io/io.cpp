#include "io/io.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>

#include <opencv2/core/persistence.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/errors.hpp"
#include "parsing/load.hpp"

namespace graspcell {
namespace fs = std::filesystem;

namespace {

std::atomic<unsigned> tmp_counter{0};

fs::path temporary_beside(const fs::path& target) {
  std::ostringstream name;
  name << '.' << target.stem().string() << ".tmp-" << ::getpid() << '-' << tmp_counter++
       << target.extension().string();
  return target.parent_path() / name.str();
}

void fsync_path(const fs::path& path, bool directory) {
  const int fd = ::open(path.c_str(), directory ? O_RDONLY | O_DIRECTORY : O_RDONLY);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

void write_atomically(const fs::path& target, const std::function<void(const fs::path&)>& write) {
  const fs::path tmp = temporary_beside(target);
  try {
    write(tmp);
    if (!fs::exists(tmp)) throw std::runtime_error("writer produced no file for " + target.string());
    fsync_path(tmp, false);
    fs::rename(tmp, target);
  } catch (...) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw;
  }
  fsync_path(target.parent_path().empty() ? fs::path(".") : target.parent_path(), true);
}

void write_text(const fs::path& target, const std::string& text) {
  write_atomically(target, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  });
}

void write_json(const fs::path& target, const nlohmann::json& value) {
  write_text(target, value.dump(2) + "\n");
}

void save_weights(const fs::path& target, const CriteriaWeights& weights, const PlanParams& plan,
                  const std::string& header) {
  write_text(target, weights_yaml(weights, plan, header));
}

nlohmann::json read_json(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file, 0, "", "cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // Byte offset to a 1-based line number.
    const size_t end = std::min(e.byte, text.size());
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(end), '\n'));
    throw InputError(file, line, "", std::string("invalid JSON: ") + e.what());
  }
}

std::vector<JsonLine> read_json_lines(std::istream& in, const fs::path& name, std::ostream& warn, bool* truncated) {
  if (truncated) *truncated = false;
  std::vector<JsonLine> lines;
  std::string text;
  int line = 0;
  while (std::getline(in, text)) {
    ++line;
    const bool blank =
        std::all_of(text.begin(), text.end(), [](char c) { return c == ' ' || c == '\t' || c == '\r'; });
    if (in.eof()) {
      // No newline after the last line: the write was cut short, the row may be incomplete.
      if (!blank) {
        warn << name.string() << ":" << line << ": warning: last line has no newline (a write cut short, e.g. by "
             << "kill -9): dropped\n";
        if (truncated) *truncated = true;
      }
      break;
    }
    if (blank) continue;
    nlohmann::json value;
    try {
      value = nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
      throw InputError(name, line, "", std::string("invalid JSON: ") + e.what());
    }
    if (!value.is_object()) throw InputError(name, line, "", "a row must be a JSON object");
    lines.push_back({std::move(value), line});
  }
  if (in.bad()) throw InputError(name, line, "", "error while reading");
  return lines;
}

std::vector<JsonLine> read_json_lines(const fs::path& file, std::ostream& warn, bool* truncated) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw InputError(file, 0, "", "cannot open file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file, 0, "", "cannot open file");
  return read_json_lines(in, file, warn, truncated);
}

void write_image(const fs::path& target, const cv::Mat& image) {
  write_atomically(target, [&](const fs::path& tmp) {
    if (!cv::imwrite(tmp.string(), image)) throw std::runtime_error("cannot write image " + tmp.string());
  });
}

cv::Mat read_image(const fs::path& file) {
  if (!fs::exists(file)) throw InputError(file, 0, "", "file does not exist");
  cv::Mat image = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  if (image.empty()) throw InputError(file, 0, "", "not a readable image");
  return image;
}

void write_pfm(const fs::path& target, const cv::Mat& image) {
  CV_Assert(image.type() == CV_32FC1);
  write_atomically(target, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out << "Pf\n" << image.cols << ' ' << image.rows << "\n-1\n";
    for (int r = image.rows - 1; r >= 0; --r) {
      out.write(reinterpret_cast<const char*>(image.ptr<float>(r)),
                static_cast<std::streamsize>(sizeof(float) * static_cast<size_t>(image.cols)));
    }
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  });
}

cv::Mat read_pfm(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file, 0, "", "cannot open file");
  std::string magic;
  long width = 0, height = 0;
  double scale = 0.0;
  in >> magic;
  if (magic != "Pf") throw InputError(file, 1, "", "not a single-channel PFM (expected 'Pf', got '" + magic + "')");
  if (!(in >> width >> height)) throw InputError(file, 2, "", "missing width and height");
  // Compared by division: width * height may overflow (found by fuzz_pfm).
  if (width <= 0 || height <= 0 || width > Limits::max_image_pixels / height)
    throw InputError(file, 2, "", "image size " + std::to_string(width) + "x" + std::to_string(height) +
                                      " out of range (1.." + std::to_string(Limits::max_image_pixels) + " pixels)");
  if (!(in >> scale) || scale == 0.0 || !std::isfinite(scale)) throw InputError(file, 3, "", "missing or zero scale");
  in.get();  // the single whitespace byte that ends the header
  cv::Mat image(static_cast<int>(height), static_cast<int>(width), CV_32FC1);
  const bool little = scale < 0.0;
  for (int r = image.rows - 1; r >= 0; --r) {
    char* row = reinterpret_cast<char*>(image.ptr<float>(r));
    in.read(row, static_cast<std::streamsize>(sizeof(float) * static_cast<size_t>(width)));
    if (in.gcount() != static_cast<std::streamsize>(sizeof(float) * static_cast<size_t>(width)))
      throw InputError(file, 0, "", "truncated: expected " + std::to_string(width * height) + " floats");
    if (!little) {
      for (long c = 0; c < width; ++c) std::reverse(row + 4 * c, row + 4 * c + 4);
    }
  }
  return image;
}

void write_camera(const fs::path& target, const CameraRig& rig) {
  write_atomically(target, [&](const fs::path& tmp) {
    cv::FileStorage fs_out(tmp.string(), cv::FileStorage::WRITE);
    if (!fs_out.isOpened()) throw std::runtime_error("cannot write " + tmp.string());
    const cv::Mat K = (cv::Mat_<double>(3, 3) << rig.fx, 0, rig.cx, 0, rig.fy, rig.cy, 0, 0, 1);
    const cv::Mat P1 = (cv::Mat_<double>(3, 4) << rig.fx, 0, rig.cx, 0, 0, rig.fy, rig.cy, 0, 0, 0, 1, 0);
    const cv::Mat P2 =
        (cv::Mat_<double>(3, 4) << rig.fx, 0, rig.cx, -rig.fx * rig.baseline, 0, rig.fy, rig.cy, 0, 0, 0, 1, 0);
    cv::Mat T(4, 4, CV_64F);
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) T.at<double>(r, c) = rig.X_WL.matrix()(r, c);
    fs_out << "image_width" << rig.width << "image_height" << rig.height;
    fs_out << "camera_matrix" << K;
    fs_out << "distortion_coefficients" << cv::Mat::zeros(1, 5, CV_64F);
    fs_out << "baseline" << rig.baseline;
    fs_out << "projection_left" << P1 << "projection_right" << P2;
    fs_out << "near" << rig.near << "far" << rig.far;
    fs_out << "T_world_left" << T;
    fs_out.release();
  });
}

namespace {

/// The rig in an opened FileStorage; errors name `file`.
CameraRig camera_in(const cv::FileStorage& fs_in, const fs::path& file) {
  CameraRig rig;
  cv::Mat K, T;
  if (fs_in["image_width"].empty() || fs_in["image_height"].empty())
    throw InputError(file, 0, "image_width", "missing image_width or image_height");
  fs_in["image_width"] >> rig.width;
  fs_in["image_height"] >> rig.height;
  fs_in["camera_matrix"] >> K;
  if (K.rows != 3 || K.cols != 3) throw InputError(file, 0, "camera_matrix", "missing or not 3x3");
  K.convertTo(K, CV_64F);
  rig.fx = K.at<double>(0, 0);
  rig.fy = K.at<double>(1, 1);
  rig.cx = K.at<double>(0, 2);
  rig.cy = K.at<double>(1, 2);
  if (fs_in["baseline"].empty()) throw InputError(file, 0, "baseline", "missing baseline");
  fs_in["baseline"] >> rig.baseline;
  if (!fs_in["near"].empty()) fs_in["near"] >> rig.near;
  if (!fs_in["far"].empty()) fs_in["far"] >> rig.far;
  fs_in["T_world_left"] >> T;
  if (!T.empty()) {
    if (T.rows != 4 || T.cols != 4) throw InputError(file, 0, "T_world_left", "not 4x4");
    T.convertTo(T, CV_64F);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) rig.X_WL.matrix()(r, c) = T.at<double>(r, c);
  }
  if (rig.width <= 0 || rig.height <= 0 || rig.fx <= 0 || rig.fy <= 0 || !(rig.baseline > 0))
    throw InputError(file, 0, "camera_matrix", "non-positive image size, focal length or baseline");
  return rig;
}

/// `source` opened with `flags`, or InputError naming `file`.
cv::FileStorage opened_storage(const std::string& source, int flags, const fs::path& file) {
  cv::FileStorage fs_in;
  try {
    fs_in.open(source, flags);
  } catch (const cv::Exception& e) {
    throw InputError(file, 0, "", std::string("not an OpenCV FileStorage file: ") + e.what());
  }
  if (!fs_in.isOpened()) throw InputError(file, 0, "", "not an OpenCV FileStorage file");
  return fs_in;
}

}  // namespace

CameraRig read_camera(const fs::path& file) {
  if (!fs::exists(file)) throw InputError(file, 0, "", "file does not exist");
  return camera_in(opened_storage(file.string(), cv::FileStorage::READ, file), file);
}

CameraRig parse_camera(const std::string& text, const fs::path& name) {
  if (text.empty()) throw InputError(name, 0, "", "not an OpenCV FileStorage file: it is empty");
  return camera_in(opened_storage(text, cv::FileStorage::READ | cv::FileStorage::MEMORY, name), name);
}

}  // namespace graspcell
