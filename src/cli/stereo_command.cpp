#include "cli/stereo_command.hpp"

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "core/errors.hpp"
#include "io/io.hpp"
#include "stereo/refine.hpp"
#include "stereo/stereo.hpp"

namespace graspcell {
namespace fs = std::filesystem;

namespace {

cv::Mat grey(const cv::Mat& image) {
  if (image.channels() == 1) return image;
  cv::Mat g;
  cv::cvtColor(image, g, image.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  return g;
}

}  // namespace

void run_stereo(const StereoRequest& request, std::ostream& log) {
  const cv::Mat left = read_image(request.left);
  const cv::Mat right = read_image(request.right);
  if (left.depth() != CV_8U) throw InputError(request.left, 0, "--left", "expected an 8-bit image");
  if (right.depth() != CV_8U) throw InputError(request.right, 0, "--right", "expected an 8-bit image");
  if (left.size() != right.size())
    throw InputError(request.right, 0, "--right",
                     "size " + std::to_string(right.cols) + "x" + std::to_string(right.rows) +
                         " differs from the left image's " + std::to_string(left.cols) + "x" +
                         std::to_string(left.rows));
  if (static_cast<long>(left.cols) * left.rows > Limits::max_image_pixels)
    throw InputError(request.left, 0, "--left", "image larger than " + std::to_string(Limits::max_image_pixels) + " pixels");
  if (request.num_disparities <= 0 || request.num_disparities % 16 != 0)
    throw InputError("", 0, "--num-disparities",
                     std::to_string(request.num_disparities) + " is not a positive multiple of 16");
  if (request.min_disparity < 0 || request.min_disparity + request.num_disparities >= left.cols)
    throw InputError("", 0, "--min-disparity", "the disparity range must lie in [0, image width)");
  std::optional<CameraRig> rig;
  if (request.camera) {
    rig = read_camera(*request.camera);
    if (rig->width != left.cols || rig->height != left.rows)
      throw InputError(*request.camera, 0, "image_width", "camera size differs from the images'");
  }

  SensorParams sensor;
  sensor.num_disparities = request.num_disparities;
  sensor.min_disparity = request.min_disparity;
  const cv::Mat disparity = compute_refined_disparity(grey(left), grey(right), sensor);
  fs::create_directories(request.out);
  write_pfm(request.out / "disparity.pfm", disparity);
  long matched = 0;
  for (int r = 0; r < disparity.rows; ++r)
    for (int c = 0; c < disparity.cols; ++c) matched += std::isfinite(disparity.at<float>(r, c)) ? 1 : 0;
  log << "stereo: " << disparity.cols << "x" << disparity.rows << ", density "
      << static_cast<double>(matched) / static_cast<double>(disparity.total()) << "\n";
  if (rig) {
    cv::Mat colour = left;
    if (left.channels() == 1) cv::cvtColor(left, colour, cv::COLOR_GRAY2BGR);
    if (left.channels() == 4) cv::cvtColor(left, colour, cv::COLOR_BGRA2BGR);
    const PointCloud cloud = triangulate(disparity, colour, *rig);
    write_ply(request.out / "cloud.ply", cloud);
    log << "stereo: " << cloud.points_W.size() << " points\n";
  }
}

}  // namespace graspcell
