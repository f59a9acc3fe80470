#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "render/render.hpp"
#include "render/tessellate.hpp"
#include "shapes/generators.hpp"

/// LeakSanitizer hook (read only in sanitizer builds): Mesa 22's OSMesa never
/// frees the osmesa_buffer that OSMesaMakeCurrent attaches to a context, so
/// every context leaks about 200 bytes inside libOSMesa at exit.
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }

namespace graspcell {
namespace {

/// The demo rig: 640x480, fx = fy = 600, left camera `height` m above the
/// origin looking straight down (rotation pi about world x).
CameraRig down_rig(double height = 0.75) {
  CameraRig rig;
  rig.X_WL = Eigen::Isometry3d::Identity();
  rig.X_WL.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  rig.X_WL.translation() = Eigen::Vector3d(0.0, 0.0, height);
  return rig;
}

/// A camera tilted `tilt` rad from straight down about world x, placed on a
/// circle of radius `distance` around the origin and looking at it.
CameraRig tilted_rig(double tilt, double distance) {
  CameraRig rig;
  // Camera z = view direction; starts as -z_W, rotated about x_W by `tilt`.
  const Eigen::Matrix3d R_WC0 = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Matrix3d R = Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitX()).toRotationMatrix() * R_WC0;
  rig.X_WL = Eigen::Isometry3d::Identity();
  rig.X_WL.linear() = R;
  rig.X_WL.translation() = -distance * R.col(2);
  return rig;
}

Scene bare_scene(const CameraRig& rig) {
  Scene scene;
  scene.seed = 7;
  scene.rig = rig;
  scene.sensor.noise_stddev = 0.0;
  scene.platform.texture.seed = 11;
  return scene;
}

/// The demo scene's two objects (box and vertical cylinder).
Scene demo_scene(const CameraRig& rig) {
  Scene scene = bare_scene(rig);
  ObjectSpec box;
  box.name = "box";
  box.shape.kind = ShapeKind::Box;
  box.shape.size = Eigen::Vector3d(0.06, 0.04, 0.05);
  box.X_WO.translation() = Eigen::Vector3d(-0.1, 0.05, 0.025);
  box.texture.colour = Eigen::Vector3d(0.8, 0.5, 0.3);
  box.texture.seed = 101;
  ObjectSpec cyl;
  cyl.name = "cylinder";
  cyl.shape.kind = ShapeKind::Cylinder;
  cyl.shape.radius = 0.03;
  cyl.shape.height = 0.08;
  cyl.X_WO.translation() = Eigen::Vector3d(0.1, -0.05, 0.04);
  cyl.texture.colour = Eigen::Vector3d(0.3, 0.6, 0.8);
  cyl.texture.seed = 202;
  scene.objects = {box, cyl};
  return scene;
}

std::vector<Eigen::Isometry3d> initial_poses(const Scene& scene) {
  std::vector<Eigen::Isometry3d> poses;
  for (const ObjectSpec& o : scene.objects) poses.push_back(o.X_WO);
  return poses;
}

/// Ray of pixel (u, v) in the camera frame, scaled so that its z is 1.
Eigen::Vector3d pixel_ray_C(const CameraRig& rig, double u, double v) {
  return Eigen::Vector3d((u - rig.cx) / rig.fx, (v - rig.cy) / rig.fy, 1.0);
}

/// Depth along the optical axis at which pixel (u, v)'s ray meets the plane
/// z_W = plane_z; also the hit point in W. Negative if it does not.
double ray_plane_depth(const CameraRig& rig, double u, double v, double plane_z, Eigen::Vector3d* p_W) {
  const Eigen::Vector3d d_W = rig.X_WL.linear() * pixel_ray_C(rig, u, v);
  const Eigen::Vector3d o_W = rig.X_WL.translation();
  if (std::abs(d_W.z()) < 1e-12) return -1.0;
  const double s = (plane_z - o_W.z()) / d_W.z();
  if (p_W) *p_W = o_W + s * d_W;
  return s;
}

/// World point seen at pixel (u, v) with GT depth z.
Eigen::Vector3d backproject_W(const CameraRig& rig, int u, int v, float z) {
  return rig.X_WL * Eigen::Vector3d(z * pixel_ray_C(rig, u, v));
}

cv::Mat grey(const cv::Mat& bgr) {
  cv::Mat g;
  cv::cvtColor(bgr, g, cv::COLOR_BGR2GRAY);
  return g;
}

// (1) Bare platform seen straight down from 0.75 m: every platform pixel has
// depth 0.75 (the ray meets z = 0 at optical-axis depth 0.75), and the mask
// is platform exactly where the ray hits inside the 0.6 x 0.6 m top face.
TEST(Render, BarePlatformDepthAndMaskStraightDown) {
  const Scene scene = bare_scene(down_rig(0.75));
  Renderer renderer(640, 480);
  const StereoFrame f = renderer.render(scene, {});
  ASSERT_EQ(f.depth.type(), CV_32F);
  ASSERT_EQ(f.mask.type(), CV_16U);
  ASSERT_EQ(f.left.type(), CV_8UC3);
  const double margin = 0.003;  // m, about 2.5 px: keep off the edge pixels
  int platform_checked = 0, background_checked = 0;
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) {
      Eigen::Vector3d p;
      const double expected = ray_plane_depth(scene.rig, u, v, 0.0, &p);
      const double inside = 0.3 - std::max(std::abs(p.x()), std::abs(p.y()));
      const int id = f.mask.at<std::uint16_t>(v, u);
      if (id == InstanceId::platform) {
        ASSERT_NEAR(f.depth.at<float>(v, u), expected, 1e-4) << "u " << u << " v " << v;
      }
      if (inside > margin) {
        ASSERT_EQ(id, InstanceId::platform) << "u " << u << " v " << v;
        ++platform_checked;
      } else if (inside < -margin) {
        ASSERT_EQ(id, InstanceId::background) << "u " << u << " v " << v;
        ASSERT_TRUE(std::isinf(f.depth.at<float>(v, u)));
        ++background_checked;
      }
    }
  }
  // The top face spans u in [79.5, 559.5] (0.3 m * 600 / 0.75 = 240 px either side).
  EXPECT_GT(platform_checked, 470 * 470);
  EXPECT_GT(background_checked, 2 * 75 * 480);
  // Columns 78 and 81 straddle the edge at u = 79.5.
  EXPECT_EQ(f.mask.at<std::uint16_t>(240, 78), InstanceId::background);
  EXPECT_EQ(f.mask.at<std::uint16_t>(240, 81), InstanceId::platform);
}

// (2) A camera tilted 30 degrees: the GT depth of every top-face pixel equals
// the ray-plane intersection's optical-axis depth, which varies over the image.
TEST(Render, TiltedCameraPlatformDepthMatchesRayPlane) {
  const Scene scene = bare_scene(tilted_rig(30.0 * M_PI / 180.0, 0.8));
  Renderer renderer(640, 480);
  const StereoFrame f = renderer.render(scene, {});
  int checked = 0;
  double min_depth = 1e9, max_depth = 0.0;
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) {
      Eigen::Vector3d p;
      const double expected = ray_plane_depth(scene.rig, u, v, 0.0, &p);
      if (expected <= 0.0) continue;
      const double inside = 0.3 - std::max(std::abs(p.x()), std::abs(p.y()));
      if (inside > 0.004) {
        ASSERT_EQ(f.mask.at<std::uint16_t>(v, u), InstanceId::platform) << u << "," << v;
        ASSERT_NEAR(f.depth.at<float>(v, u), expected, 1e-4) << u << "," << v;
        min_depth = std::min(min_depth, expected);
        max_depth = std::max(max_depth, expected);
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 100000);
  EXPECT_GT(max_depth - min_depth, 0.2);  // the tilt makes depth vary across the image
}

// (3) The demo box (0.06 x 0.04 x 0.05 m at (-0.1, 0.05, 0.025)) from 0.75 m:
// top centre (-0.1, 0.05, 0.05) is at camera (-0.1, -0.05, 0.70), pixel
// u = 600 * -0.1 / 0.7 + 319.5 = 233.79, v = 600 * -0.05 / 0.7 + 239.5 = 196.64.
// The top face projects to 51.43 x 34.29 = 1763.3 px; the whole silhouette
// to the convex hull of the 8 projected corners.
TEST(Render, BoxTopDepthMaskAndSilhouette) {
  const Scene scene = demo_scene(down_rig(0.75));
  Renderer renderer(640, 480);
  const StereoFrame f = renderer.render(scene, initial_poses(scene));
  const int box_id = InstanceId::first_object;
  EXPECT_EQ(f.mask.at<std::uint16_t>(197, 234), box_id);
  EXPECT_NEAR(f.depth.at<float>(197, 234), 0.75 - 0.05, 1e-4);

  int top = 0, all = 0;
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) {
      if (f.mask.at<std::uint16_t>(v, u) != box_id) continue;
      ++all;
      if (std::abs(f.depth.at<float>(v, u) - 0.70f) < 1e-4f) ++top;
    }
  }
  const double top_area = (0.06 * 600 / 0.7) * (0.04 * 600 / 0.7);
  EXPECT_NEAR(top, top_area, 0.03 * top_area);
  // Exactly: pixel centres with u in [208.07, 259.5), v in [179.5, 213.79):
  // columns 209..259 (51) and rows 180..213 (34).
  EXPECT_EQ(top, 51 * 34);

  std::vector<cv::Point2f> corners;
  const Eigen::Isometry3d X_CW = scene.rig.X_WL.inverse();
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d p_W(-0.1 + ((i & 1) ? 0.03 : -0.03), 0.05 + ((i & 2) ? 0.02 : -0.02), (i & 4) ? 0.05 : 0.0);
    const Eigen::Vector3d p_C = X_CW * p_W;
    corners.emplace_back(static_cast<float>(600 * p_C.x() / p_C.z() + 319.5),
                         static_cast<float>(600 * p_C.y() / p_C.z() + 239.5));
  }
  std::vector<cv::Point2f> hull;
  cv::convexHull(corners, hull);
  const double silhouette = cv::contourArea(hull);
  EXPECT_GT(silhouette, top_area * 1.05);  // the sides facing the camera axis show
  EXPECT_NEAR(all, silhouette, 0.02 * silhouette);

  // The cylinder's top centre (0.1, -0.05, 0.08): camera (0.1, 0.05, 0.67).
  const int cyl_u = static_cast<int>(std::lround(600 * 0.1 / 0.67 + 319.5));
  const int cyl_v = static_cast<int>(std::lround(600 * 0.05 / 0.67 + 239.5));
  EXPECT_EQ(f.mask.at<std::uint16_t>(cyl_v, cyl_u), InstanceId::first_object + 1);
  EXPECT_NEAR(f.depth.at<float>(cyl_v, cyl_u), 0.67, 1e-4);
}

/// Normalised cross-correlation of a (2r+1)^2 patch of `a` at (u, v) with `b`
/// at (u - d, v).
double ncc(const cv::Mat& a, const cv::Mat& b, int u, int v, int d, int r) {
  cv::Mat pa = a(cv::Rect(u - r, v - r, 2 * r + 1, 2 * r + 1));
  cv::Mat pb = b(cv::Rect(u - d - r, v - r, 2 * r + 1, 2 * r + 1));
  cv::Mat fa, fb;
  pa.convertTo(fa, CV_64F);
  pb.convertTo(fb, CV_64F);
  fa -= cv::mean(fa)[0];
  fb -= cv::mean(fb)[0];
  return fa.dot(fb) / std::sqrt(fa.dot(fa) * fb.dot(fb));
}

/// Disparity with the best NCC in [d0 - 6, d0 + 6], refined by a parabola.
double best_disparity(const cv::Mat& l, const cv::Mat& r, int u, int v, int d0, double* peak) {
  int best = d0;
  double best_score = -2.0;
  for (int d = d0 - 6; d <= d0 + 6; ++d) {
    const double s = ncc(l, r, u, v, d, 7);
    if (s > best_score) {
      best_score = s;
      best = d;
    }
  }
  const double sm = ncc(l, r, u, v, best - 1, 7), sp = ncc(l, r, u, v, best + 1, 7);
  *peak = best_score;
  const double denom = sm - 2 * best_score + sp;
  return best + (denom < 0 ? 0.5 * (sm - sp) / denom : 0.0);
}

// (4) Stereo geometry: x_right = x_left - fx * b / z. Platform at z = 0.75:
// d = 600 * 0.06 / 0.75 = 48 px; box top at z = 0.70: d = 51.43 px.
TEST(Render, StereoDisparityMatchesBaseline) {
  Scene scene = demo_scene(down_rig(0.75));
  scene.sensor.noise_stddev = 2.0;
  Renderer renderer(640, 480);
  const StereoFrame f = renderer.render(scene, initial_poses(scene));
  const cv::Mat l = grey(f.left), r = grey(f.right);
  const std::vector<cv::Point> platform_points = {{200, 100}, {320, 240}, {450, 380}, {500, 120}, {150, 400}};
  for (const cv::Point& p : platform_points) {
    ASSERT_EQ(f.mask.at<std::uint16_t>(p), InstanceId::platform);
    double peak = 0;
    const double d = best_disparity(l, r, p.x, p.y, 48, &peak);
    EXPECT_NEAR(d, 48.0, 0.3) << p;
    EXPECT_GT(peak, 0.8) << p;
    EXPECT_LT(ncc(l, r, p.x, p.y, 45, 7), peak - 0.2) << p;
  }
  double peak = 0;
  const double d_box = best_disparity(l, r, 234, 197, 51, &peak);
  EXPECT_NEAR(d_box, 600 * 0.06 / 0.70, 0.3);
  EXPECT_GT(peak, 0.8);
}

/// Mean over a region of the local (7x7) intensity stddev, and the region's
/// global stddev. Region pixels come from `region` after a 4-px erosion.
void texture_stats(const cv::Mat& g, const cv::Mat& region, double* local, double* global, int* count) {
  cv::Mat eroded;
  cv::erode(region, eroded, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(9, 9)));
  cv::Mat gf, mean, sq;
  g.convertTo(gf, CV_64F);
  cv::blur(gf, mean, cv::Size(7, 7));
  cv::blur(gf.mul(gf), sq, cv::Size(7, 7));
  cv::Mat local_sd;
  cv::sqrt(cv::max(sq - mean.mul(mean), 0.0), local_sd);
  *count = cv::countNonZero(eroded);
  *local = *count > 0 ? cv::mean(local_sd, eroded)[0] : 0.0;
  cv::Scalar m, s;
  cv::meanStdDev(gf, m, s, eroded);
  *global = s[0];
}

// (5) Texture contrast, with a 40-degree tilted camera and no sensor noise:
// the platform, each object's top face and each object's vertical faces all
// show grey-level variation, at the 7-px (~6 mm) scale too.
TEST(Render, TextureHasContrastOnTopAndVerticalFaces) {
  Scene scene = demo_scene(tilted_rig(40.0 * M_PI / 180.0, 0.7));
  Renderer renderer(640, 480);
  const StereoFrame f = renderer.render(scene, initial_poses(scene));
  const cv::Mat g = grey(f.left);
  const double top_z[2] = {0.05, 0.08};

  cv::Mat platform = (f.mask == InstanceId::platform);
  double local = 0, global = 0;
  int count = 0;
  texture_stats(g, platform, &local, &global, &count);
  EXPECT_GT(count, 50000);
  EXPECT_GT(global, 10.0);
  EXPECT_GT(local, 6.0);

  for (int i = 0; i < 2; ++i) {
    cv::Mat top = cv::Mat::zeros(f.mask.size(), CV_8U), side = top.clone();
    for (int v = 0; v < 480; ++v) {
      for (int u = 0; u < 640; ++u) {
        if (f.mask.at<std::uint16_t>(v, u) != InstanceId::first_object + i) continue;
        const Eigen::Vector3d p_W = backproject_W(scene.rig, u, v, f.depth.at<float>(v, u));
        if (std::abs(p_W.z() - top_z[i]) < 1e-3) {
          top.at<std::uint8_t>(v, u) = 255;
        } else if (p_W.z() > 0.005 && p_W.z() < top_z[i] - 0.005) {
          side.at<std::uint8_t>(v, u) = 255;
        }
      }
    }
    texture_stats(g, top, &local, &global, &count);
    EXPECT_GT(count, 300) << "object " << i << " top";
    EXPECT_GT(global, 8.0) << "object " << i << " top";
    EXPECT_GT(local, 5.0) << "object " << i << " top";
    texture_stats(g, side, &local, &global, &count);
    EXPECT_GT(count, 300) << "object " << i << " side";
    EXPECT_GT(local, 3.0) << "object " << i << " side";
  }
}

bool same_bytes(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type() || !a.isContinuous() || !b.isContinuous()) return false;
  return std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

// (6) Determinism: the same scene renders to identical bytes twice in one
// renderer and in a second renderer; a different seed changes only the
// noise; left and right noise are independent with the requested stddev.
TEST(Render, DeterministicAndSeededNoise) {
  Scene scene = demo_scene(tilted_rig(20.0 * M_PI / 180.0, 0.75));
  scene.sensor.noise_stddev = 2.0;
  Renderer a(640, 480);
  const StereoFrame f1 = a.render(scene, initial_poses(scene));
  const StereoFrame f2 = a.render(scene, initial_poses(scene));
  Renderer b(640, 480);
  const StereoFrame f3 = b.render(scene, initial_poses(scene));
  for (const StereoFrame* f : {&f2, &f3}) {
    EXPECT_TRUE(same_bytes(f1.left, f->left));
    EXPECT_TRUE(same_bytes(f1.right, f->right));
    EXPECT_TRUE(same_bytes(f1.depth, f->depth));
    EXPECT_TRUE(same_bytes(f1.mask, f->mask));
  }

  // Without ground truth: the same pair, no depth and no mask.
  const StereoFrame pair_only = a.render(scene, initial_poses(scene), false);
  EXPECT_TRUE(same_bytes(f1.left, pair_only.left));
  EXPECT_TRUE(same_bytes(f1.right, pair_only.right));
  EXPECT_TRUE(pair_only.depth.empty());
  EXPECT_TRUE(pair_only.mask.empty());

  Scene other = scene;
  other.seed = scene.seed + 1;
  const StereoFrame g = a.render(other, initial_poses(other));
  EXPECT_FALSE(same_bytes(f1.left, g.left));
  EXPECT_FALSE(same_bytes(f1.right, g.right));
  EXPECT_TRUE(same_bytes(f1.depth, g.depth));
  EXPECT_TRUE(same_bytes(f1.mask, g.mask));

  Scene clean = scene;
  clean.sensor.noise_stddev = 0.0;
  const StereoFrame c = a.render(clean, initial_poses(clean));
  cv::Mat nl, nr, cl, cr;
  cv::subtract(f1.left, c.left, nl, cv::noArray(), CV_32F);
  cv::subtract(f1.right, c.right, nr, cv::noArray(), CV_32F);
  // Use channel 0 of pixels well inside [0, 255] (no saturation).
  std::vector<cv::Mat> chl, chr;
  cv::split(nl, chl);
  cv::split(nr, chr);
  const cv::Mat ok = (c.mask != InstanceId::background);
  cv::Scalar ml, sl, mr, sr;
  cv::meanStdDev(chl[0], ml, sl, ok);
  cv::meanStdDev(chr[0], mr, sr, ok);
  EXPECT_NEAR(sl[0], 2.0, 0.1);
  EXPECT_NEAR(sr[0], 2.0, 0.1);
  EXPECT_NEAR(ml[0], 0.0, 0.05);
  const double corr = chl[0].dot(chr[0]) / std::sqrt(chl[0].dot(chl[0]) * chr[0].dot(chr[0]));
  EXPECT_LT(std::abs(corr), 0.05);
  // Same noise in all three channels (luminance noise).
  EXPECT_EQ(cv::norm(chl[0], chl[1], cv::NORM_INF, ok), 0.0);
}

/// Whether the segment from a to b passes through the axis-aligned box
/// [lo, hi] (slab test).
bool segment_hits_box(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& lo,
                      const Eigen::Vector3d& hi) {
  double t0 = 0.0, t1 = 1.0;
  const Eigen::Vector3d d = b - a;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-12) {
      if (a[i] < lo[i] || a[i] > hi[i]) return false;
      continue;
    }
    double ta = (lo[i] - a[i]) / d[i], tb = (hi[i] - a[i]) / d[i];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

// The projector adds its dots to every platform pixel it lights, and leaves
// alone the pixels in a post's shadow (found by casting the segment from the
// seen platform point to the projector against the post) and those outside
// its frustum. The dots are seeded.
TEST(Render, ProjectorLightsWhatItSeesAndNotItsShadow) {
  Scene scene = bare_scene(down_rig());
  ObjectSpec post;
  post.name = "post";
  post.shape.kind = ShapeKind::Box;
  post.shape.size = Eigen::Vector3d(0.04, 0.04, 0.15);
  post.X_WO.translation() = Eigen::Vector3d(0.0, 0.0, 0.075);
  post.texture.seed = 3;
  scene.objects = {post};
  Renderer renderer(640, 480);
  const StereoFrame plain = renderer.render(scene, initial_poses(scene));
  Projector projector;
  projector.offset = Eigen::Vector3d(0.2, 0.0, 0.0);  // left camera frame: +x_W
  projector.seed = 5;
  scene.projector = projector;
  const StereoFrame lit = renderer.render(scene, initial_poses(scene));
  EXPECT_TRUE(same_bytes(plain.depth, lit.depth));
  EXPECT_TRUE(same_bytes(plain.mask, lit.mask));

  const CameraRig& rig = scene.rig;
  Eigen::Isometry3d X_WP = rig.X_WL;
  X_WP.translate(projector.offset_in(scene.rig));
  const Eigen::Vector3d p_WP = X_WP.translation();
  const Eigen::Vector3d half(0.02, 0.02, 0.075), centre(0.0, 0.0, 0.075);
  const Eigen::Vector3d margin = Eigen::Vector3d::Constant(0.003);
  int shadow = 0, shadow_changed = 0, outside = 0, outside_changed = 0, open = 0, open_brighter = 0;
  double open_gain = 0.0;
  for (int v = 0; v < rig.height; ++v) {
    for (int u = 0; u < rig.width; ++u) {
      if (plain.mask.at<std::uint16_t>(v, u) != InstanceId::platform) continue;
      const double z = plain.depth.at<float>(v, u);
      const Eigen::Vector3d p_W = rig.X_WL * Eigen::Vector3d((u - rig.cx) / rig.fx * z, (v - rig.cy) / rig.fy * z, z);
      const Eigen::Vector3d p_P = X_WP.inverse() * p_W;
      const double up = rig.fx * p_P.x() / p_P.z() + rig.cx, vp = rig.fy * p_P.y() / p_P.z() + rig.cy;
      const cv::Vec3b a = plain.left.at<cv::Vec3b>(v, u), b = lit.left.at<cv::Vec3b>(v, u);
      const bool changed = a != b;
      if (up < -2.0 || up > rig.width + 1.0 || vp < -2.0 || vp > rig.height + 1.0) {
        ++outside;
        outside_changed += changed;
      } else if (up > 2.0 && up < rig.width - 3.0 && vp > 2.0 && vp < rig.height - 3.0) {
        if (segment_hits_box(p_W, p_WP, centre - half + margin, centre + half - margin)) {
          ++shadow;
          shadow_changed += changed;
        } else if (!segment_hits_box(p_W, p_WP, centre - half - margin, centre + half + margin)) {
          ++open;
          open_brighter += b[1] > a[1];
          open_gain += static_cast<double>(b[1]) - a[1];
        }
      }
    }
  }
  // Shadow: 0.15 m post, projector 0.2 m to its side, 0.75 m up: a 0.05 x
  // 0.04 m patch (about 1300 px, less the 3 mm margins and what the post
  // hides); outside the frustum: platform x_W < -0.2 m (about 80 x 480 px).
  EXPECT_GT(shadow, 600);
  EXPECT_EQ(shadow_changed, 0);
  EXPECT_GT(outside, 20000);
  EXPECT_EQ(outside_changed, 0);
  EXPECT_GT(open, 100000);
  // Half the cells lit, blended between cell centres: all but the pixels
  // between four dark cells (1/16) gain light.
  EXPECT_GT(open_brighter, 0.85 * open);
  EXPECT_GT(open_gain / open, 10.0);

  // Seeded: the same seed gives the same pair, another seed another one.
  const StereoFrame again = renderer.render(scene, initial_poses(scene));
  EXPECT_TRUE(same_bytes(lit.left, again.left));
  EXPECT_TRUE(same_bytes(lit.right, again.right));
  scene.projector->seed = 6;
  const StereoFrame reseeded = renderer.render(scene, initial_poses(scene));
  EXPECT_FALSE(same_bytes(lit.left, reseeded.left));
  // And without the projector the renderer draws as before it was used.
  scene.projector.reset();
  const StereoFrame plain_again = renderer.render(scene, initial_poses(scene));
  EXPECT_TRUE(same_bytes(plain.left, plain_again.left));
  EXPECT_TRUE(same_bytes(plain.right, plain_again.right));
}

// A projector without an offset sits mid-baseline of the rig it lights,
// whatever the baseline: the same image as the offset given explicitly,
// and not the image of a projector at another baseline's midpoint.
TEST(Render, ProjectorWithoutOffsetSitsMidBaselineOfItsRig) {
  Scene scene = demo_scene(down_rig(0.75));
  scene.rig.baseline = 0.12;
  Renderer renderer(640, 480);
  scene.projector = Projector{};
  const StereoFrame unset = renderer.render(scene, initial_poses(scene));
  scene.projector->offset = Eigen::Vector3d(0.06, 0.0, 0.0);
  const StereoFrame explicit_mid = renderer.render(scene, initial_poses(scene));
  scene.projector->offset = Eigen::Vector3d(0.03, 0.0, 0.0);
  const StereoFrame other = renderer.render(scene, initial_poses(scene));
  EXPECT_TRUE(same_bytes(unset.left, explicit_mid.left));
  EXPECT_TRUE(same_bytes(unset.right, explicit_mid.right));
  EXPECT_FALSE(same_bytes(unset.left, other.left));
}

/// A closed axis-aligned box of full extents `size` as 12 triangles (CCW
/// seen from outside), centred at the origin.
TriangleMesh box_mesh(const Eigen::Vector3d& size) {
  TriangleMesh m;
  const Eigen::Vector3d h = 0.5 * size;
  for (int i = 0; i < 8; ++i) {
    m.vertices.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
  }
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

// (7) A mesh object renders with its id; its silhouette and shading equal
// those of the same box given as ShapeKind::Box; an obstacle gets
// first_obstacle.
TEST(Render, MeshObjectAndObstacleIds) {
  Scene scene = bare_scene(down_rig(0.75));
  ObjectSpec mesh;
  mesh.shape.kind = ShapeKind::Mesh;
  mesh.shape.mesh = box_mesh(Eigen::Vector3d(0.05, 0.03, 0.04));
  mesh.X_WO.translation() = Eigen::Vector3d(0.05, 0.08, 0.02);
  mesh.X_WO.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  ObstacleSpec wall;
  wall.shape.kind = ShapeKind::Box;
  wall.shape.size = Eigen::Vector3d(0.02, 0.2, 0.1);
  wall.X_WO.translation() = Eigen::Vector3d(-0.2, -0.05, 0.05);
  scene.objects = {mesh};
  scene.obstacles = {wall};
  Renderer renderer(640, 480);
  const StereoFrame fm = renderer.render(scene, initial_poses(scene));

  // Mesh top centre (0.05, 0.08, 0.04): camera (0.05, -0.08, 0.71).
  const int u = static_cast<int>(std::lround(600 * 0.05 / 0.71 + 319.5));
  const int v = static_cast<int>(std::lround(600 * -0.08 / 0.71 + 239.5));
  EXPECT_EQ(fm.mask.at<std::uint16_t>(v, u), InstanceId::first_object);
  EXPECT_NEAR(fm.depth.at<float>(v, u), 0.71, 1e-4);
  // Wall top centre (-0.2, -0.05, 0.1): camera (-0.2, 0.05, 0.65).
  const int wu = static_cast<int>(std::lround(600 * -0.2 / 0.65 + 319.5));
  const int wv = static_cast<int>(std::lround(600 * 0.05 / 0.65 + 239.5));
  EXPECT_EQ(fm.mask.at<std::uint16_t>(wv, wu), InstanceId::first_obstacle);
  EXPECT_NEAR(fm.depth.at<float>(wv, wu), 0.65, 1e-4);

  Scene as_box = scene;
  as_box.objects[0].shape.kind = ShapeKind::Box;
  as_box.objects[0].shape.size = Eigen::Vector3d(0.05, 0.03, 0.04);
  const StereoFrame fb = renderer.render(as_box, initial_poses(as_box));
  const int n_mesh = cv::countNonZero(fm.mask == InstanceId::first_object);
  const int n_box = cv::countNonZero(fb.mask == InstanceId::first_object);
  EXPECT_GT(n_mesh, 1000);
  EXPECT_NEAR(n_mesh, n_box, 0.005 * n_box);
  // Flat normals from the mesh triangles' planes shade like the box's face
  // normals (same texture seed, same body frame, no sensor noise).
  cv::Mat both = (fm.mask == InstanceId::first_object) & (fb.mask == InstanceId::first_object);
  cv::Mat diff;
  cv::absdiff(grey(fm.left), grey(fb.left), diff);
  EXPECT_LT(cv::mean(diff, both)[0], 1.0);
}

/// The first object covers the same pixels (over 1000) in `a` and `b`, at
/// the same depths.
void expect_same_object_pixels(const StereoFrame& a, const StereoFrame& b) {
  const cv::Mat mine = a.mask == InstanceId::first_object;
  EXPECT_GT(cv::countNonZero(mine), 1000);
  EXPECT_EQ(cv::countNonZero(mine != (b.mask == InstanceId::first_object)), 0);
  cv::Mat depth_diff;
  cv::absdiff(a.depth, b.depth, depth_diff);
  EXPECT_EQ(cv::countNonZero((depth_diff > 1e-6f) & mine), 0);
}

// Back faces are culled for the kinds whose surfaces are closed and wound
// outward (box, cylinder, a generator's pieces, the platform), never for a
// mesh file: a tube (its bore's walls face inward) and an L-bracket render
// as the same triangles given as a mesh do, and a mesh wound inside out
// covers the same pixels at the same depths as the right way round.
TEST(Render, CullingKeepsEverySurfaceTheCameraSees) {
  Renderer renderer(640, 480);
  const CameraRig rig = down_rig(0.75);
  for (const ShapeSpec& compound : {make_tube(TubeParams{}), make_l_bracket(LBracketParams{})}) {
    Scene scene = bare_scene(rig);
    ObjectSpec object;
    object.shape = compound;
    object.X_WO.translation() = Eigen::Vector3d(0.02, -0.03, 0.03);
    object.X_WO.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d(1.0, 1.0, 0.0).normalized()).toRotationMatrix();
    scene.objects = {object};
    Scene as_mesh = scene;
    as_mesh.objects[0].shape.kind = ShapeKind::Mesh;
    expect_same_object_pixels(renderer.render(scene, initial_poses(scene)),
                              renderer.render(as_mesh, initial_poses(as_mesh)));
  }
  Scene scene = bare_scene(rig);
  ObjectSpec mesh;
  mesh.shape.kind = ShapeKind::Mesh;
  mesh.shape.mesh = box_mesh(Eigen::Vector3d(0.05, 0.03, 0.04));
  mesh.X_WO.translation() = Eigen::Vector3d(0.05, 0.08, 0.02);
  scene.objects = {mesh};
  Scene inside_out = scene;
  for (Eigen::Vector3i& t : inside_out.objects[0].shape.mesh.triangles) std::swap(t[1], t[2]);
  expect_same_object_pixels(renderer.render(scene, initial_poses(scene)),
                            renderer.render(inside_out, initial_poses(inside_out)));
}

// The GL projection puts OpenCV pixel (u, v) at window (u + 0.5, v + 0.5) and
// maps near/far to NDC depth -1/+1 (hand-computed for the demo intrinsics).
TEST(Render, ProjectionMatchesOpenCvIntrinsics) {
  const CameraRig rig = down_rig();
  const Eigen::Matrix4d P = gl_projection(rig);
  const Eigen::Vector3d p_C(0.1, -0.05, 0.7);
  const Eigen::Vector4d clip = P * p_C.homogeneous();
  const double x_win = (clip.x() / clip.w() + 1.0) * 0.5 * rig.width;
  const double y_win = (clip.y() / clip.w() + 1.0) * 0.5 * rig.height;
  EXPECT_NEAR(x_win, 600 * 0.1 / 0.7 + 319.5 + 0.5, 1e-9);
  EXPECT_NEAR(y_win, 600 * -0.05 / 0.7 + 239.5 + 0.5, 1e-9);
  const Eigen::Vector4d n = P * Eigen::Vector4d(0, 0, rig.near, 1), f = P * Eigen::Vector4d(0, 0, rig.far, 1);
  EXPECT_NEAR(n.z() / n.w(), -1.0, 1e-12);
  EXPECT_NEAR(f.z() / f.w(), 1.0, 1e-12);
}

/// Checks every triangle of `g` is CCW seen from outside a convex body
/// centred at the origin, and that non-zero vertex normals point outward.
void expect_outward(const render_detail::Geometry& g) {
  auto vec = [&](unsigned i) {
    const render_detail::Vertex& v = g.vertices.at(i);
    return Eigen::Vector3d(v.p[0], v.p[1], v.p[2]);
  };
  for (std::size_t t = 0; t + 2 < g.indices.size(); t += 3) {
    const Eigen::Vector3d a = vec(g.indices[t]), b = vec(g.indices[t + 1]), c = vec(g.indices[t + 2]);
    const Eigen::Vector3d n = (b - a).cross(c - a);
    EXPECT_GT(n.dot((a + b + c) / 3.0), 0.0) << "triangle " << t / 3;
  }
  for (const render_detail::Vertex& v : g.vertices) {
    const Eigen::Vector3d p(v.p[0], v.p[1], v.p[2]), n(v.n[0], v.n[1], v.n[2]);
    EXPECT_GT(n.dot(p), 0.0);
    EXPECT_NEAR(n.norm(), 1.0, 1e-6);
  }
}

// Tessellation: triangle counts, outward winding and normals, exact extents.
TEST(Render, TessellationIsClosedAndOutward) {
  render_detail::Geometry box;
  render_detail::append_box(Eigen::Vector3d(0.06, 0.04, 0.05), Eigen::Vector3d::Zero(), box);
  EXPECT_EQ(box.indices.size(), 36u);
  expect_outward(box);
  for (const render_detail::Vertex& v : box.vertices) {
    EXPECT_NEAR(std::abs(v.p[0]), 0.03, 1e-7);
    EXPECT_NEAR(std::abs(v.p[1]), 0.02, 1e-7);
    EXPECT_NEAR(std::abs(v.p[2]), 0.025, 1e-7);
  }
  render_detail::Geometry cyl;
  render_detail::append_cylinder(0.03, 0.08, kCylinderSegments, cyl);
  EXPECT_EQ(cyl.indices.size(), 3u * 4u * kCylinderSegments);
  expect_outward(cyl);

  render_detail::Geometry mesh;
  TriangleMesh bad;
  bad.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  bad.triangles = {{0, 1, 3}};
  EXPECT_THROW(render_detail::append_mesh(bad, mesh), std::invalid_argument);
}

TEST(Render, RejectsBadInput) {
  Scene scene = demo_scene(down_rig());
  Renderer renderer(320, 240);
  EXPECT_THROW(renderer.render(scene, initial_poses(scene)), std::invalid_argument);  // 640x480 > 320x240
  scene.rig.width = 320;
  scene.rig.height = 240;
  EXPECT_THROW(renderer.render(scene, {}), std::invalid_argument);  // 0 poses for 2 objects
  EXPECT_NO_THROW(renderer.render(scene, initial_poses(scene)));
  scene.platform.texture.feature_size = 0.0;
  EXPECT_THROW(renderer.render(scene, initial_poses(scene)), std::invalid_argument);
  cv::Mat grey_image(4, 4, CV_8U);
  EXPECT_THROW(add_sensor_noise(grey_image, 1.0, 1), std::invalid_argument);
}

}  // namespace
}  // namespace graspcell
