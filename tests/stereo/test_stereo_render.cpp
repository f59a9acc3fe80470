// Stereo on the rendered demo scene, checked against the renderer's ground
// truth depth on object pixels.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "render/render.hpp"
#include "stereo/stereo.hpp"

#include "demo_scene.hpp"

/// LeakSanitizer hook (read only in sanitizer builds): Mesa 22's OSMesa keeps
/// about 200 bytes per context after OSMesaDestroyContext (tools/lsan.supp).
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }

namespace graspcell {
namespace {

TEST(StereoOnRender, DepthMatchesGroundTruthOnObjects) {
  const Scene scene = testing::demo_scene();
  Renderer renderer(scene.rig.width, scene.rig.height);
  const StereoFrame frame =
      renderer.render(scene, {scene.objects[0].X_WO, scene.objects[1].X_WO});
  const cv::Mat depth = depth_from_disparity(compute_disparity(frame.left, frame.right, scene.sensor),
                                             scene.rig);
  const cv::Mat objects = (frame.mask >= InstanceId::first_object) & (frame.mask < InstanceId::first_obstacle);
  // Interior: at least 3 px from an object's silhouette, where matching
  // windows do not straddle an occlusion edge.
  cv::Mat interior;
  cv::erode(objects, interior, cv::Mat(), cv::Point(-1, -1), 3);

  struct Stats {
    double density, median, within_5mm;
  };
  const auto stats = [&](const cv::Mat& region) {
    std::vector<double> errors;
    int pixels = 0;
    for (int v = 0; v < depth.rows; ++v)
      for (int u = 0; u < depth.cols; ++u) {
        if (!region.at<std::uint8_t>(v, u)) continue;
        ++pixels;
        const float z = depth.at<float>(v, u);
        if (std::isfinite(z)) errors.push_back(std::abs(z - frame.depth.at<float>(v, u)));
      }
    EXPECT_GT(pixels, 1000);
    std::sort(errors.begin(), errors.end());
    const auto within = std::upper_bound(errors.begin(), errors.end(), 0.005) - errors.begin();
    return Stats{static_cast<double>(errors.size()) / pixels, errors[errors.size() / 2],
                 static_cast<double>(within) / errors.size()};
  };
  // At 0.7 m one pixel of disparity is 13.6 mm of depth, so the issue's
  // 1 mm median is 0.07 px: SGBM alone (pixel locking, ~0.2 px) misses it,
  // the sub-pixel re-fit meets it (docs/sensing.md).
  const Stats in = stats(interior);
  EXPECT_GE(in.density, 0.99);
  EXPECT_LT(in.median, 0.001);
  EXPECT_GE(in.within_5mm, 0.93);
  // All object pixels, silhouettes and seen sides included: the issue's
  // goals (>= 98 % valid, median <= 1 mm).
  const Stats all = stats(objects);
  EXPECT_GE(all.density, 0.98);
  EXPECT_LE(all.median, 0.001);
  EXPECT_GE(all.within_5mm, 0.80);
}

}  // namespace
}  // namespace graspcell
