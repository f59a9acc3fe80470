// Stereo on the rendered demo scene, checked against the renderer's ground
// truth depth on object pixels.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include <opencv2/core/utility.hpp>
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

// The sub-pixel re-fit at fractional disparities: the demo's platform seen
// from heights where it lies at 48 + 0.25, 0.5 and 0.75 px. SGBM alone is
// off by up to 0.19 px there (pixel locking); the re-fit with a bicubic warp
// left 0.026 px of bias at a quarter pixel and 0.097 px median error at a
// half. Measured now: |median| <= 0.003 px; median |error| 0.023-0.024 px,
// 0.040 px at a half.
TEST(StereoOnRender, SubpixelRefitIsUnbiasedAtFractionalDisparities) {
  Scene scene = testing::demo_scene();
  Renderer renderer(scene.rig.width, scene.rig.height);
  const double fb = scene.rig.fx * scene.rig.baseline;
  for (const double fraction : {0.0, 0.25, 0.5, 0.75}) {
    scene.rig.X_WL.translation().z() = fb / (48.0 + fraction);
    const StereoFrame frame = renderer.render(scene, {scene.objects[0].X_WO, scene.objects[1].X_WO});
    const cv::Mat disparity = compute_disparity(frame.left, frame.right, scene.sensor);
    // Platform pixels 10 px or more from anything else.
    cv::Mat far_from_edges;
    cv::distanceTransform(frame.mask == InstanceId::platform, far_from_edges, cv::DIST_L2, 3);
    std::vector<double> signed_errors, errors;
    for (int v = 0; v < disparity.rows; ++v)
      for (int u = scene.sensor.min_disparity + scene.sensor.num_disparities; u < disparity.cols; ++u) {
        if (far_from_edges.at<float>(v, u) < 10.0f) continue;
        const float d = disparity.at<float>(v, u);
        if (!std::isfinite(d)) continue;
        const double e = d - fb / frame.depth.at<float>(v, u);
        signed_errors.push_back(e);
        errors.push_back(std::abs(e));
      }
    ASSERT_GT(signed_errors.size(), 100000u) << fraction;
    std::nth_element(signed_errors.begin(), signed_errors.begin() + signed_errors.size() / 2, signed_errors.end());
    std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
    EXPECT_LT(std::abs(signed_errors[signed_errors.size() / 2]), 0.01) << "fraction " << fraction;
    EXPECT_LT(errors[errors.size() / 2], 0.05) << "fraction " << fraction;
  }
}

// Active stereo: with every texture's contrast at zero, the demo scene's
// objects show SGBM only their shading; the projector's dots (fixed on the
// surfaces, seen alike by both cameras) make their interiors measurable.
// Measured: within 2 mm 0.08 passive, 0.92 active (the rest: seen sides);
// median 7.1 mm against 0.15 mm.
TEST(StereoOnRender, ProjectorMakesTexturelessObjectsMeasurable) {
  Scene scene = testing::demo_scene();
  scene.platform.texture.contrast = 0.0;
  for (ObjectSpec& o : scene.objects) o.texture.contrast = 0.0;
  Renderer renderer(scene.rig.width, scene.rig.height);
  struct Result {
    double within_2mm;  ///< share of interior object pixels within 2 mm of the truth
    double median;      ///< m, median absolute error of the valid ones
  };
  const auto measure = [&](const Scene& s) {
    const StereoFrame frame = renderer.render(s, {s.objects[0].X_WO, s.objects[1].X_WO});
    const cv::Mat depth = depth_from_disparity(compute_disparity(frame.left, frame.right, s.sensor), s.rig);
    cv::Mat interior;
    cv::erode((frame.mask >= InstanceId::first_object) & (frame.mask < InstanceId::first_obstacle), interior,
              cv::Mat(), cv::Point(-1, -1), 3);
    std::vector<double> errors;
    int pixels = 0, within = 0;
    for (int v = 0; v < depth.rows; ++v)
      for (int u = 0; u < depth.cols; ++u) {
        if (!interior.at<std::uint8_t>(v, u)) continue;
        ++pixels;
        const float z = depth.at<float>(v, u);
        if (!std::isfinite(z)) continue;
        const double e = std::abs(z - frame.depth.at<float>(v, u));
        errors.push_back(e);
        within += e <= 0.002;
      }
    EXPECT_GT(pixels, 2000);
    std::sort(errors.begin(), errors.end());
    return Result{static_cast<double>(within) / pixels, errors.empty() ? 1.0 : errors[errors.size() / 2]};
  };
  const Result passive = measure(scene);
  scene.projector = Projector{};
  const Result active = measure(scene);
  std::printf("within 2 mm: passive %.3f, active %.3f; median: passive %.2f mm, active %.2f mm\n",
              passive.within_2mm, active.within_2mm, 1000 * passive.median, 1000 * active.median);
  EXPECT_LT(passive.within_2mm, 0.5);
  EXPECT_GT(active.within_2mm, 0.8);
  EXPECT_LT(active.median, 0.001);
}

// The fattening trim against ground truth on generated separated scenes
// (graspcell generate --seed 1..3 --objects 5, at the generated poses):
// platform pixels that stereo claims for a nearer surface (disparity more
// than 1 px above the truth), and object pixels it gives a farther one,
// with the trim off and on. Measured: 1383 -> 821 and 1155 -> 1403.
TEST(StereoOnRender, FatteningTrimReturnsPlatformPixelsWithoutLosingObjects) {
  struct Errors {
    int platform_nearer = 0, object_farther = 0;
  };
  Errors off, on;
  int edge_trim = 0;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const Scene scene = testing::generated_scene(seed, 5);
    std::vector<Eigen::Isometry3d> poses;
    for (const ObjectSpec& object : scene.objects) poses.push_back(object.X_WO);
    Renderer renderer(scene.rig.width, scene.rig.height);
    const StereoFrame frame = renderer.render(scene, poses);
    const double fb = scene.rig.fx * scene.rig.baseline;
    edge_trim = scene.sensor.edge_trim;
    const auto count = [&](int trim, Errors& e) {
      Scene trimmed = scene;
      trimmed.sensor.edge_trim = trim;
      const cv::Mat d = compute_scene_disparity(frame.left, frame.right, trimmed);
      for (int v = 0; v < d.rows; ++v)
        for (int u = 0; u < d.cols; ++u) {
          const float measured = d.at<float>(v, u), z = frame.depth.at<float>(v, u);
          if (!std::isfinite(measured) || !std::isfinite(z)) continue;
          const double truth = fb / z;
          const int id = frame.mask.at<std::uint16_t>(v, u);
          if (id == InstanceId::platform && measured > truth + 1.0) ++e.platform_nearer;
          if (id >= InstanceId::first_object && id < InstanceId::first_obstacle && measured < truth - 1.0)
            ++e.object_farther;
        }
    };
    count(0, off);
    count(edge_trim, on);
  }
  ASSERT_GT(edge_trim, 0);
  EXPECT_GT(off.platform_nearer, 500);  // the fattening is there to trim
  EXPECT_LT(on.platform_nearer, 0.8 * off.platform_nearer) << off.platform_nearer << " -> " << on.platform_nearer;
  // It costs fewer object pixels than it returns platform pixels.
  EXPECT_LT(on.object_farther - off.object_farther, 0.6 * (off.platform_nearer - on.platform_nearer))
      << off.object_farther << " -> " << on.object_farther;
}


// The workspace window never loses an object pixel: every ground-truth
// object and platform pixel lies in its ROI with its true disparity inside
// the searched band, and the windowed matcher is at least as dense there as
// the full-frame one.
TEST(StereoOnRender, WorkspaceWindowKeepsEveryObjectPixel) {
  const Scene scene = testing::demo_scene();
  Renderer renderer(scene.rig.width, scene.rig.height);
  const StereoFrame frame =
      renderer.render(scene, {scene.objects[0].X_WO, scene.objects[1].X_WO});
  const WorkspaceWindow window = workspace_window(scene.rig, scene.platform, scene.sensor);
  // The demo's 0.25 m workspace over its platform: 32 of the sensor's 64 disparities.
  EXPECT_EQ(window.num_disparities, 32);
  EXPECT_GE(window.min_disparity, scene.sensor.min_disparity);
  const double fb = scene.rig.fx * scene.rig.baseline;
  int object_pixels = 0, lost_full = 0, lost_window = 0;
  const cv::Mat full = compute_disparity(frame.left, frame.right, scene.sensor);
  const cv::Mat windowed = compute_disparity(frame.left, frame.right, scene.sensor, window);
  for (int v = 0; v < frame.mask.rows; ++v)
    for (int u = 0; u < frame.mask.cols; ++u) {
      const int id = frame.mask.at<std::uint16_t>(v, u);
      if (id < InstanceId::platform || id >= InstanceId::first_obstacle) continue;
      const double d = fb / frame.depth.at<float>(v, u);
      ASSERT_TRUE(window.roi.contains(cv::Point(u, v))) << u << ", " << v;
      ASSERT_GT(d, window.min_disparity) << u << ", " << v;
      ASSERT_LT(d, window.min_disparity + window.num_disparities - 1) << u << ", " << v;
      if (id < InstanceId::first_object) continue;
      ++object_pixels;
      lost_full += std::isfinite(full.at<float>(v, u)) ? 0 : 1;
      lost_window += std::isfinite(windowed.at<float>(v, u)) ? 0 : 1;
    }
  EXPECT_GT(object_pixels, 3000);
  EXPECT_LE(lost_window, lost_full);
  // Off: the whole image and the sensor's range.
  SensorParams off = scene.sensor;
  off.workspace_height = 0.0;
  const WorkspaceWindow all = workspace_window(scene.rig, scene.platform, off);
  EXPECT_EQ(all.roi, cv::Rect(0, 0, scene.rig.width, scene.rig.height));
  EXPECT_EQ(all.min_disparity, scene.sensor.min_disparity);
  EXPECT_EQ(all.num_disparities, scene.sensor.num_disparities);
}

// A camera higher above a smaller platform: the ROI is the platform's
// footprint (plus the workspace's height), not the whole image, and pixels
// outside it are +inf.
TEST(StereoOnRender, WorkspaceWindowCropsToTheFootprint) {
  Scene scene = testing::demo_scene();
  scene.platform.size = Eigen::Vector2d(0.3, 0.3);
  SensorParams sensor = scene.sensor;
  sensor.workspace_height = 0.1;
  const WorkspaceWindow window = workspace_window(scene.rig, scene.platform, sensor);
  // Footprint edge at 0.15 m: u = 319.5 +- 600 * 0.15 / 0.65 (the top at 0.1 m) = +-138.5 px.
  EXPECT_NEAR(window.roi.x, 319.5 - 138.5 - 4, 2);
  EXPECT_NEAR(window.roi.x + window.roi.width, 319.5 + 138.5 + 4, 2);
  Renderer renderer(scene.rig.width, scene.rig.height);
  const StereoFrame frame =
      renderer.render(scene, {scene.objects[0].X_WO, scene.objects[1].X_WO});
  const cv::Mat d = compute_disparity(frame.left, frame.right, sensor, window);
  int outside_finite = 0, inside_object = 0, inside_object_valid = 0;
  for (int v = 0; v < d.rows; ++v)
    for (int u = 0; u < d.cols; ++u) {
      const bool inside = window.roi.contains(cv::Point(u, v));
      if (!inside && std::isfinite(d.at<float>(v, u))) ++outside_finite;
      const int id = frame.mask.at<std::uint16_t>(v, u);
      if (inside && id >= InstanceId::first_object && id < InstanceId::first_obstacle) {
        ++inside_object;
        inside_object_valid += std::isfinite(d.at<float>(v, u)) ? 1 : 0;
      }
    }
  EXPECT_EQ(outside_finite, 0);
  EXPECT_GT(inside_object, 1000);
  EXPECT_GE(inside_object_valid, 0.98 * inside_object);
}

// Coarse to fine: on generated scenes (objects anywhere on the platform) the
// full-resolution regions hold every object, each region searching the
// disparities its coarse match saw (plus slack), so object pixels are
// matched as well as by full-resolution matching over the whole window: as
// many valid, the same median error against the truth, most within 0.1 px
// of it (a narrower search changes SGBM's path costs a little); the rest of
// the platform keeps a sub-pixel half-resolution match of its own.
TEST(StereoOnRender, CoarseToFineMatchesObjectsAtFullResolution) {
  int object_pixels = 0, object_same = 0, everywhere_valid = 0, coarse_to_fine_valid = 0;
  std::vector<double> everywhere_errors, coarse_to_fine_errors;  // px, object pixels valid in both
  std::vector<double> platform_errors;  // px
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const Scene scene = testing::generated_scene(seed, 5);
    ASSERT_GT(scene.sensor.detail_height, 0.0);
    std::vector<Eigen::Isometry3d> poses;
    for (const ObjectSpec& object : scene.objects) poses.push_back(object.X_WO);
    Renderer renderer(scene.rig.width, scene.rig.height);
    const StereoFrame frame = renderer.render(scene, poses);
    Scene fine = scene;
    fine.sensor.detail_height = 0.0;
    const cv::Mat everywhere = compute_scene_disparity(frame.left, frame.right, fine);
    const cv::Mat coarse_to_fine = compute_scene_disparity(frame.left, frame.right, scene);
    const cv::Mat objects = (frame.mask >= InstanceId::first_object) & (frame.mask < InstanceId::first_obstacle);
    cv::Mat far_from_objects;  // platform pixels 30 px or more from any object
    cv::dilate(objects, far_from_objects, cv::Mat(), cv::Point(-1, -1), 30);
    far_from_objects = (far_from_objects == 0) & (frame.mask == InstanceId::platform);
    const double fb = scene.rig.fx * scene.rig.baseline;
    for (int v = 0; v < frame.mask.rows; ++v)
      for (int u = 0; u < frame.mask.cols; ++u) {
        const float a = everywhere.at<float>(v, u), b = coarse_to_fine.at<float>(v, u);
        const double truth = fb / frame.depth.at<float>(v, u);
        if (objects.at<std::uint8_t>(v, u)) {
          ++object_pixels;
          object_same += (!std::isfinite(a) && !std::isfinite(b)) || std::abs(a - b) < 0.1f ? 1 : 0;
          everywhere_valid += std::isfinite(a) ? 1 : 0;
          coarse_to_fine_valid += std::isfinite(b) ? 1 : 0;
          if (std::isfinite(a) && std::isfinite(b)) {
            everywhere_errors.push_back(std::abs(a - truth));
            coarse_to_fine_errors.push_back(std::abs(b - truth));
          }
        } else if (far_from_objects.at<std::uint8_t>(v, u) && u - truth >= 1.0) {
          // (the right camera sees the point: its match lies inside the right image)
          platform_errors.push_back(std::isfinite(b) ? std::abs(b - truth) : 1e9);
        }
      }
  }
  ASSERT_GT(object_pixels, 10000);
  ASSERT_GT(platform_errors.size(), 100000u);
  const auto median = [](std::vector<double> e) {
    std::nth_element(e.begin(), e.begin() + static_cast<std::ptrdiff_t>(e.size() / 2), e.end());
    return e[e.size() / 2];
  };
  EXPECT_GE(coarse_to_fine_valid, everywhere_valid - 0.003 * object_pixels)
      << coarse_to_fine_valid << " against " << everywhere_valid << " of " << object_pixels;
  EXPECT_LE(median(coarse_to_fine_errors), 1.03 * median(everywhere_errors))
      << median(coarse_to_fine_errors) << " against " << median(everywhere_errors) << " px";
  EXPECT_GT(object_same, 0.95 * object_pixels) << object_same << " of " << object_pixels;
  // Platform pixels the right camera also sees, matched at half resolution.
  std::sort(platform_errors.begin(), platform_errors.end());
  EXPECT_LT(platform_errors[platform_errors.size() / 2], 0.05);
  EXPECT_LT(platform_errors[platform_errors.size() * 95 / 100], 0.15);
}

// The full-resolution regions are matched side by side, one region per
// thread, or one after another over all threads (docs/sensing.md, "Coarse to
// fine"): the disparities are the same bytes on 1 to 4 threads.
TEST(StereoOnRender, CoarseToFineIsTheSameOnAnyThreadCount) {
  const int threads = cv::getNumThreads();
  for (std::uint64_t seed : {1u, 2u}) {
    const Scene scene = testing::generated_scene(seed, 5);
    std::vector<Eigen::Isometry3d> poses;
    for (const ObjectSpec& object : scene.objects) poses.push_back(object.X_WO);
    Renderer renderer(scene.rig.width, scene.rig.height);
    const StereoFrame frame = renderer.render(scene, poses, false);
    cv::setNumThreads(1);
    const cv::Mat one = compute_scene_disparity(frame.left, frame.right, scene);
    for (int n : {2, 3, 4}) {
      cv::setNumThreads(n);
      const cv::Mat many = compute_scene_disparity(frame.left, frame.right, scene);
      ASSERT_EQ(many.size(), one.size());
      EXPECT_EQ(0, std::memcmp(many.data, one.data, one.total() * one.elemSize())) << "seed " << seed << ", " << n;
    }
  }
  cv::setNumThreads(threads);
}

// A small cube in a corner of the platform, far from everything else, is
// found by the coarse pass and matched at full resolution like the rest.
TEST(StereoOnRender, CoarseToFineFindsASmallObjectInACorner) {
  Scene scene = testing::demo_scene();
  scene.objects.resize(1);
  scene.objects[0].shape.size = Eigen::Vector3d(0.02, 0.02, 0.02);
  scene.objects[0].X_WO.translation() = Eigen::Vector3d(0.24, 0.17, 0.01);
  Renderer renderer(scene.rig.width, scene.rig.height);
  const StereoFrame frame = renderer.render(scene, {scene.objects[0].X_WO});
  Scene fine = scene;
  fine.sensor.detail_height = 0.0;
  const cv::Mat everywhere = compute_scene_disparity(frame.left, frame.right, fine);
  const cv::Mat coarse_to_fine = compute_scene_disparity(frame.left, frame.right, scene);
  int pixels = 0, same = 0, valid = 0;
  for (int v = 0; v < frame.mask.rows; ++v)
    for (int u = 0; u < frame.mask.cols; ++u) {
      if (frame.mask.at<std::uint16_t>(v, u) != InstanceId::first_object) continue;
      ++pixels;
      const float a = everywhere.at<float>(v, u), b = coarse_to_fine.at<float>(v, u);
      valid += std::isfinite(b) ? 1 : 0;
      same += std::isfinite(b) && std::abs(a - b) < 0.1f ? 1 : 0;
    }
  ASSERT_GT(pixels, 200);
  EXPECT_GT(valid, 0.98 * pixels);
  EXPECT_GT(same, 0.98 * pixels) << same << " of " << pixels;
}

}  // namespace
}  // namespace graspcell
