// End to end: render the demo scene, stereo, triangulate, build the model.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "model/model.hpp"
#include "render/render.hpp"
#include "stereo/stereo.hpp"

#include "../stereo/demo_scene.hpp"

/// LeakSanitizer hook (read only in sanitizer builds): Mesa 22's OSMesa keeps
/// about 200 bytes per context after OSMesaDestroyContext (tools/lsan.supp).
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }

namespace graspcell {
namespace {

TEST(ModelPipeline, DemoSceneGivesTheBoxAndTheCylinder) {
  const Scene scene = testing::demo_scene();
  Renderer renderer(scene.rig.width, scene.rig.height);
  const StereoFrame frame = renderer.render(scene, {scene.objects[0].X_WO, scene.objects[1].X_WO});
  const PointCloud cloud =
      triangulate(compute_disparity(frame.left, frame.right, scene.sensor), frame.left, scene.rig);
  const SurfaceModel model = build_model(cloud, scene.platform, scene.obstacles, scene.model, scene.seed);

  EXPECT_LT(std::acos(std::min(1.0, model.platform_normal.z())), 0.5 * M_PI / 180.0);
  ASSERT_EQ(model.objects.size(), 2u);
  // Objects come in row-major order of their first cell: the cylinder
  // (y = -0.05) before the box (y = 0.05).
  const ModelObject& cylinder = model.objects[0];
  const ModelObject& box = model.objects[1];
  // Stereo depth at 0.7 m is biased by up to ~3 mm (SGBM sub-pixel locking),
  // so heights get 5 mm; the model stays small.
  EXPECT_NEAR(box.z_top, 0.05, 0.005);
  EXPECT_NEAR(cylinder.z_top, 0.08, 0.005);
  EXPECT_LT((box.centroid_W.head<2>() - Eigen::Vector2d(-0.1, 0.05)).norm(), 0.005);
  EXPECT_LT((cylinder.centroid_W.head<2>() - Eigen::Vector2d(0.1, -0.05)).norm(), 0.005);
  EXPECT_EQ(box.extrusions.size(), 1u);
  EXPECT_LE(cylinder.extrusions.size(), 2u);
  double box_area = 0.0;
  for (const auto& e : box.extrusions) box_area = std::max(box_area, signed_area(e.polygon));
  EXPECT_NEAR(box_area / (0.06 * 0.04), 1.0, 0.10);
}

}  // namespace
}  // namespace graspcell
