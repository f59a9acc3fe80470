/// Criterion 1 against the space the cameras could not see (criteria.hpp,
/// swept_gripper_unseen).
#include <algorithm>
#include <array>
#include <cmath>

#include "plan/criteria.hpp"

namespace graspcell::plan_detail {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

/// A convex polygon in the (z, t) plane: a column's heights z against the sweep's parameter t.
struct ZtPolygon {
  std::array<Vector2d, 16> v;
  int n = 0;
};

/// Keeps the part of `poly` where a·(z, t) <= b.
void clip(ZtPolygon& poly, const Vector2d& a, double b) {
  ZtPolygon out;
  for (int i = 0; i < poly.n; ++i) {
    const Vector2d& p = poly.v[static_cast<size_t>(i)];
    const Vector2d& q = poly.v[static_cast<size_t>((i + 1) % poly.n)];
    const double fp = a.dot(p) - b;
    const double fq = a.dot(q) - b;
    if (fp <= 0.0 && out.n < 16) out.v[static_cast<size_t>(out.n++)] = p;
    if (((fp < 0.0 && fq > 0.0) || (fp > 0.0 && fq < 0.0)) && out.n < 16)
      out.v[static_cast<size_t>(out.n++)] = p + (fp / (fp - fq)) * (q - p);
  }
  poly = out;
}

/// True if the vertical segment at world (x, y) from z0 to z1 meets the
/// interior (shrunk by kTouchTolerance) of `box` swept by `sweep`: some z in
/// [z0, z1] and t in [0, 1] with (x, y, z) - t sweep inside the box.
bool column_in_swept_box(const OrientedBox& box, const Vector3d& sweep, const Vector2d& xy, double z0, double z1) {
  const Eigen::Matrix3d Rt = box.X_WB.linear().transpose();
  const Vector3d a0 = Rt * (Vector3d(xy.x(), xy.y(), 0.0) - box.X_WB.translation());
  const Vector3d e = Rt.col(2);  // z_W in the box frame
  const Vector3d v = Rt * sweep;
  ZtPolygon poly;
  poly.v[0] = {z0, 0.0};
  poly.v[1] = {z1, 0.0};
  poly.v[2] = {z1, 1.0};
  poly.v[3] = {z0, 1.0};
  poly.n = 4;
  for (int i = 0; i < 3 && poly.n > 0; ++i) {
    const double limit = box.half_extents(i) - kTouchTolerance;
    // a0_i + z e_i - t v_i within [-limit, limit]
    clip(poly, Vector2d(e(i), -v(i)), limit - a0(i));
    if (poly.n > 0) clip(poly, Vector2d(-e(i), v(i)), limit + a0(i));
  }
  return poly.n > 0;
}

}  // namespace

bool swept_gripper_unseen(const UnseenSpace& unseen, const std::vector<GripperBox>& boxes_W, const Vector3d& sweep) {
  if (unseen.empty()) return false;
  const double cell = unseen.cell_size;
  const int block_rows = static_cast<int>(unseen.block_top.size()) / std::max(1, unseen.block_cols);
  for (const auto& part : boxes_W) {
    const OrientedBox& box = part.box;
    Eigen::AlignedBox3d hull;
    for (int i = 0; i < 8; ++i) {
      const Vector3d s((i & 1) ? 1.0 : -1.0, (i & 2) ? 1.0 : -1.0, (i & 4) ? 1.0 : -1.0);
      const Vector3d c = box.X_WB * Vector3d(s.cwiseProduct(box.half_extents));
      hull.extend(c);
      hull.extend(c + sweep);
    }
    const double z_low = hull.min().z();
    const int c0 = std::max(0, static_cast<int>(std::floor((hull.min().x() - unseen.origin.x()) / cell)));
    const int c1 = std::min(unseen.cols - 1, static_cast<int>(std::floor((hull.max().x() - unseen.origin.x()) / cell)));
    const int r0 = std::max(0, static_cast<int>(std::floor((hull.min().y() - unseen.origin.y()) / cell)));
    const int r1 = std::min(unseen.rows - 1, static_cast<int>(std::floor((hull.max().y() - unseen.origin.y()) / cell)));
    if (c0 > c1 || r0 > r1) continue;
    constexpr int B = UnseenSpace::kBlock;
    for (int br = r0 / B; br <= std::min(block_rows - 1, r1 / B); ++br)
      for (int bc = c0 / B; bc <= std::min(unseen.block_cols - 1, c1 / B); ++bc) {
        if (unseen.block_top[static_cast<size_t>(br) * unseen.block_cols + bc] <= z_low + kTouchTolerance) continue;
        for (int row = std::max(r0, br * B); row <= std::min(r1, br * B + B - 1); ++row)
          for (int col = std::max(c0, bc * B); col <= std::min(c1, bc * B + B - 1); ++col) {
            const size_t i = static_cast<size_t>(row) * unseen.cols + col;
            const double top = unseen.top[i];
            const double floor = unseen.floor[i];
            if (top <= floor || top <= z_low + kTouchTolerance) continue;
            const Vector2d xy(unseen.origin.x() + (col + 0.5) * cell, unseen.origin.y() + (row + 0.5) * cell);
            if (column_in_swept_box(box, sweep, xy, floor, top)) return true;
          }
      }
  }
  return false;
}

}  // namespace graspcell::plan_detail
