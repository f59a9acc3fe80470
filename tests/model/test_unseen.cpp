// unseen_space against hand-computed shadows of one box extrusion.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "model/model.hpp"

namespace graspcell {
namespace {

constexpr double kCell = 0.001;  // m
constexpr double kH = 0.05;      // box height (m)
constexpr double kCz = 0.75;     // camera height (m)

/// A 20 x 20 mm box, 50 mm high, spanning x 0.10..0.12, y -0.01..0.01.
SurfaceModel box_model() {
  SurfaceModel model;
  ModelObject o;
  o.extrusions.push_back({{{0.10, -0.01}, {0.12, -0.01}, {0.12, 0.01}, {0.10, 0.01}}, 0.0, kH});
  o.z_top = kH;
  model.objects.push_back(o);
  return model;
}

std::size_t cell_at(const UnseenSpace& u, double x, double y) {
  const int col = static_cast<int>(std::floor((x - u.origin.x()) / u.cell_size));
  const int row = static_cast<int>(std::floor((y - u.origin.y()) / u.cell_size));
  EXPECT_TRUE(col >= 0 && row >= 0 && col < u.cols && row < u.rows) << x << ", " << y;
  return static_cast<std::size_t>(row) * u.cols + col;
}

/// Outside the grid nothing is unseen.
bool unseen_at(const UnseenSpace& u, double x, double y) {
  const Eigen::Vector2d rel = (Eigen::Vector2d(x, y) - u.origin) / u.cell_size;
  if (rel.x() < 0 || rel.y() < 0 || rel.x() >= u.cols || rel.y() >= u.rows) return false;
  const std::size_t i = cell_at(u, x, y);
  return u.top[i] > u.floor[i];
}

TEST(UnseenSpace, ABoxCastsItsShadowAwayFromTheCameraAlongTheLineThroughItsTopEdge) {
  const UnseenSpace u = unseen_space(box_model(), {{0.0, 0.0, kCz}}, kCell);
  ASSERT_FALSE(u.empty());
  // On the box: the floor is its top, nothing unseen above it.
  EXPECT_NEAR(u.floor[cell_at(u, 0.11, 0.0)], kH, 1e-6);
  EXPECT_FALSE(unseen_at(u, 0.11, 0.0));
  // Behind the far edge (x = 0.12) the line from the camera through the edge,
  // z = 0.75 - 0.7 x / 0.12, reaches the platform at x = 0.12857. Cells are
  // 1 mm and the line falls 5.8 mm per mm, so heights agree within 1.5 cells of it.
  const double slope = (kCz - kH) / 0.12;
  for (double x = 0.1205; x < 0.128; x += kCell) {
    const std::size_t i = cell_at(u, x, 0.0);
    const double expected = kCz - slope * x;
    EXPECT_NEAR(u.top[i], expected, 1.5 * kCell * slope) << x;
    EXPECT_NEAR(u.floor[i], 0.0, 1e-9) << x;
  }
  EXPECT_TRUE(unseen_at(u, 0.1215, 0.0));
  // Beyond the shadow, on the side facing the camera, and beside the box: seen.
  EXPECT_FALSE(unseen_at(u, 0.1315, 0.0));
  EXPECT_FALSE(unseen_at(u, 0.0975, 0.0));
  EXPECT_FALSE(unseen_at(u, 0.11, 0.0135));
  EXPECT_FALSE(unseen_at(u, 0.11, -0.0135));
}

TEST(UnseenSpace, TwoCamerasGiveTheUnionOfTheirShadows) {
  // A second camera at x = 0.2 sees the box from the other side: its shadow
  // lies at x < 0.10, reaching the platform 0.05 * 0.1 / 0.7 = 7.1 mm out.
  const UnseenSpace one = unseen_space(box_model(), {{0.0, 0.0, kCz}}, kCell);
  const UnseenSpace two = unseen_space(box_model(), {{0.0, 0.0, kCz}, {0.2, 0.0, kCz}}, kCell);
  EXPECT_FALSE(unseen_at(one, 0.0975, 0.0));
  EXPECT_TRUE(unseen_at(two, 0.0975, 0.0));
  EXPECT_FALSE(unseen_at(two, 0.0905, 0.0));
  EXPECT_TRUE(unseen_at(two, 0.1215, 0.0));
  // Every block's top bounds the columns in it.
  for (int row = 0; row < two.rows; ++row)
    for (int col = 0; col < two.cols; ++col) {
      const std::size_t i = static_cast<std::size_t>(row) * two.cols + col;
      if (two.top[i] <= two.floor[i]) continue;
      const std::size_t b = static_cast<std::size_t>(row / UnseenSpace::kBlock) * two.block_cols +
                            col / UnseenSpace::kBlock;
      EXPECT_GE(two.block_top[b], two.top[i]);
    }
}

TEST(UnseenSpace, ACameraDirectlyAboveOrBelowTheTopCastsNothingFar) {
  // Right above the box's centre the longest shadow is 0.05 * 0.0141 / 0.7 = 1 mm.
  const UnseenSpace above = unseen_space(box_model(), {{0.11, 0.0, kCz}}, kCell);
  EXPECT_FALSE(unseen_at(above, 0.1235, 0.0));
  EXPECT_FALSE(unseen_at(above, 0.0965, 0.0));
  // A camera lower than the top sees under nothing: no shadow is cast.
  const UnseenSpace low = unseen_space(box_model(), {{0.0, 0.0, 0.03}}, kCell);
  for (std::size_t i = 0; i < low.top.size(); ++i) EXPECT_LE(low.top[i], low.floor[i]);
}

TEST(UnseenSpace, EmptyForAModelWithoutExtrusionsAndRejectsABadCell) {
  EXPECT_TRUE(unseen_space(SurfaceModel{}, {{0.0, 0.0, kCz}}, kCell).empty());
  EXPECT_THROW(unseen_space(box_model(), {{0.0, 0.0, kCz}}, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace graspcell
