// The comparison tool's measures (tools/decomposition): coverage() of the
// L-bracket by its own two pieces and by its single hull, hand-computed, and
// HACD's pieces of the same bracket.
#include <vector>

#include <gtest/gtest.h>

#include "hacd.hpp"
#include "shapes/convex.hpp"
#include "shapes/generators.hpp"
#include "volume.hpp"

namespace graspcell {
namespace {

// Default bracket: plate 0.08 x 0.04 x 0.01 m under a 0.01 x 0.04 x 0.05 m
// wall at one end; cross-section (x, z) area 0.0013 m^2. Its hull adds the
// triangle from the plate's far top edge to the wall's top inner edge, legs
// 0.07 and 0.05 m: 0.00175 m^2, 1.75 / 1.3 = 134.6 % of the bracket.
constexpr double kHullExcess = 0.00175 / 0.0013;

TEST(Coverage, LBracketByItsPiecesAndByItsHull) {
  const ShapeSpec l = make_l_bracket(LBracketParams{});
  const Coverage own = coverage(l.mesh, l.pieces, 80);
  EXPECT_NEAR(own.hull_sum, 0.0, 1e-9);
  EXPECT_LT(own.filled, 0.02);
  EXPECT_LT(own.missed, 0.02);
  const Coverage hull = coverage(l.mesh, {make_piece(l.mesh.vertices)}, 80);
  EXPECT_NEAR(hull.hull_sum, kHullExcess, 1e-9);
  EXPECT_NEAR(hull.filled, kHullExcess, 0.03 * kHullExcess);
  EXPECT_LT(hull.missed, 0.02);
}

TEST(Coverage, NoPiecesCoverNothing) {
  const ShapeSpec l = make_l_bracket(LBracketParams{});
  const Coverage none = coverage(l.mesh, {}, 80);
  EXPECT_EQ(none.hull_sum, 0.0);
  EXPECT_EQ(none.filled, 0.0);
  EXPECT_EQ(none.missed, 0.0);
}

// HACD at a concavity of 1 % of the diagonal, with face points, keeps the
// bracket's inner corner: pieces that cover it without filling in most of the
// triangle. (Without face points it measures concavity only at the 24
// corners of this coarse mesh and returns the single hull.)
TEST(Hacd, LBracketPiecesCoverIt) {
  const ShapeSpec l = make_l_bracket(LBracketParams{});
  HacdParams p;
  p.concavity = 20.0;
  p.add_face_points = true;
  const std::vector<ConvexPiece> pieces = hacd_decompose(l.mesh, p);
  ASSERT_GE(pieces.size(), 2u);
  for (const ConvexPiece& piece : pieces) EXPECT_LE(piece.points.size(), p.max_hull_vertices);
  const Coverage c = coverage(l.mesh, pieces, 80);
  EXPECT_LT(c.missed, 0.02);
  EXPECT_LT(c.filled, 0.5 * kHullExcess);
}

}  // namespace
}  // namespace graspcell
