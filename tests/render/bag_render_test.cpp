// How a plastic-bagged object looks to the camera (docs/render.md, "Plastic
// bags"): drawn as its bag shell, less texture, a specular sheen, and the
// bag's ground-truth depth and mask.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include <opencv2/imgproc.hpp>

#include "render/render.hpp"
#include "shapes/bag.hpp"

/// LeakSanitizer hook (sanitizer builds only): OSMesa leaks ~200 bytes per context.
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }

namespace graspcell {
namespace {

/// The demo rig looking straight down from 0.75 m, no sensor noise, one
/// demo box (0.06 x 0.04 x 0.05 m, orange, contrast 0.6) at the origin.
Scene box_scene(bool bagged) {
  Scene scene;
  scene.seed = 7;
  scene.rig.X_WL.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  scene.rig.X_WL.translation() = Eigen::Vector3d(0.0, 0.0, 0.75);
  scene.sensor.noise_stddev = 0.0;
  scene.platform.texture.seed = 11;
  ObjectSpec box;
  box.name = "box";
  box.shape.kind = ShapeKind::Box;
  box.shape.size = Eigen::Vector3d(0.06, 0.04, 0.05);
  box.X_WO.translation() = Eigen::Vector3d(0.0, 0.0, 0.03);  // a settled bagged box floats ~5 mm in its bag
  box.texture.colour = Eigen::Vector3d(0.8, 0.45, 0.2);
  box.texture.contrast = 0.6;
  box.texture.feature_size = 0.003;
  box.texture.seed = 5;
  if (bagged) {
    BagSpec bag;
    bag.seed = 3;
    build_bag(box.shape, bag);
    box.bag = bag;
  }
  scene.objects.push_back(box);
  return scene;
}

struct Look {
  double highpass_stddev = 0.0;  ///< grey levels: texture contrast on the object
  double max_grey = 0.0;         ///< brightest object pixel
  int pixels = 0;                ///< object pixels in the mask
  float centre_depth = 0.0f;     ///< m, ground-truth depth at the image centre
};

/// Statistics of the object's pixels in the left image over `region` (the
/// bare box's top face, eroded by 5 px, for both: the same pixels, away from
/// the bag's rounded rim whose shading is shape, not texture).
Look look(const StereoFrame& f, const cv::Mat& region) {
  cv::Mat grey;
  cv::cvtColor(f.left, grey, cv::COLOR_BGR2GRAY);
  grey.convertTo(grey, CV_32F);
  cv::Mat blur;
  cv::GaussianBlur(grey, blur, cv::Size(0, 0), 1.0);
  const cv::Mat high = grey - blur;
  Look l;
  cv::Scalar mean, stddev;
  cv::meanStdDev(high, mean, stddev, region);
  l.highpass_stddev = stddev[0];
  double lo = 0.0, hi = 0.0;
  const cv::Mat mask = f.mask == InstanceId::first_object;
  cv::minMaxLoc(grey, &lo, &hi, nullptr, nullptr, mask);
  l.max_grey = hi;
  l.pixels = cv::countNonZero(mask);
  l.centre_depth = f.depth.at<float>(f.depth.rows / 2, f.depth.cols / 2);
  return l;
}

class BagRender : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    Renderer renderer(640, 480);
    const Scene bare = box_scene(false), bag = box_scene(true);
    const std::vector<Eigen::Isometry3d> poses = {bare.objects[0].X_WO};
    const StereoFrame bare_frame = renderer.render(bare, poses);
    cv::Mat region;
    cv::erode(bare_frame.mask == InstanceId::first_object, region,
              cv::getStructuringElement(cv::MORPH_RECT, cv::Size(11, 11)));
    bare_ = new Look(look(bare_frame, region));
    bag_ = new Look(look(renderer.render(bag, poses), region));
    std::cout << "bare: high-pass stddev " << bare_->highpass_stddev << ", max grey " << bare_->max_grey << ", "
              << bare_->pixels << " px, centre depth " << bare_->centre_depth << " m\n"
              << "bag:  high-pass stddev " << bag_->highpass_stddev << ", max grey " << bag_->max_grey << ", "
              << bag_->pixels << " px, centre depth " << bag_->centre_depth << " m\n";
  }
  static void TearDownTestSuite() {
    delete bare_;
    delete bag_;
  }
  static Look* bare_;
  static Look* bag_;
};
Look* BagRender::bare_ = nullptr;
Look* BagRender::bag_ = nullptr;

// Measured (640x480, straight down from 0.75 m): high-pass stddev 5.5 grey
// levels on the film (its texture plus the shading of its folds and sheen)
// vs 6.9 on the bare box; brightest pixel 233 vs 181.
TEST_F(BagRender, FilmHasLessTextureContrastThanTheBareItem) {
  EXPECT_LT(bag_->highpass_stddev, 0.9 * bare_->highpass_stddev);
  // Faint texture remains for stereo to match on.
  EXPECT_GT(bag_->highpass_stddev, 2.0);
}

TEST_F(BagRender, FilmHasASpecularHighlight) { EXPECT_GT(bag_->max_grey, bare_->max_grey + 30.0); }

TEST_F(BagRender, MaskAndDepthAreTheBags) {
  // The bag is inflated by 6 mm all round, with flaps beyond: a larger mask.
  EXPECT_GT(bag_->pixels, bare_->pixels * 1.3);
  // Its top (with folds and the neck's tuft at the centre) is above the
  // box's top (0.75 - 0.055 = 0.695 m from the camera).
  EXPECT_NEAR(bare_->centre_depth, 0.695f, 1e-4);
  EXPECT_LT(bag_->centre_depth, 0.695f - 0.006f);
}

}  // namespace
}  // namespace graspcell
