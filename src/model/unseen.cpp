/// The space the cameras could not see: shadows of the model's extrusions
/// cast on a height grid (model.hpp, unseen_space).
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "model/model.hpp"

namespace graspcell {
namespace {

/// Cameras at or below this height above a top cast no shadow of it (m).
constexpr double kMinCameraHeight = 1e-3;
/// The grid reaches at most this far beyond the extrusions (m): a camera
/// barely above a top would cast a shadow of any length.
constexpr double kMaxReach = 0.5;

}  // namespace

UnseenSpace unseen_space(const SurfaceModel& model, const std::vector<Eigen::Vector3d>& camera_centres_W,
                         double cell_size) {
  if (!(cell_size > 0.0)) throw std::invalid_argument("unseen_space: cell_size must be > 0");
  UnseenSpace space;
  Eigen::AlignedBox2d footprint;
  double highest = 0.0;
  for (const auto& object : model.objects)
    for (const auto& e : object.extrusions) {
      for (const auto& v : e.polygon) footprint.extend(v);
      highest = std::max(highest, e.z_top);
    }
  if (footprint.isEmpty() || highest <= 0.0) return space;

  // The longest shadow: the highest top at the footprint corner farthest from a camera.
  double reach = 0.0;
  for (const auto& c : camera_centres_W) {
    if (c.z() - highest < kMinCameraHeight) continue;
    double r = 0.0;
    for (int k = 0; k < 4; ++k)
      r = std::max(r, (footprint.corner(static_cast<Eigen::AlignedBox2d::CornerType>(k)) - c.head<2>()).norm());
    reach = std::max(reach, highest * r / (c.z() - highest));
  }
  const double margin = std::min(reach, kMaxReach) + 2.0 * cell_size;
  space.cell_size = cell_size;
  space.origin = footprint.min() - Eigen::Vector2d::Constant(margin);
  const Eigen::Vector2d size = footprint.sizes() + Eigen::Vector2d::Constant(2.0 * margin);
  space.cols = std::max(1, static_cast<int>(std::ceil(size.x() / cell_size)));
  space.rows = std::max(1, static_cast<int>(std::ceil(size.y() / cell_size)));
  const std::size_t cells = static_cast<std::size_t>(space.cols) * static_cast<std::size_t>(space.rows);
  space.floor.assign(cells, 0.0f);
  space.top.assign(cells, 0.0f);
  auto index = [&](int col, int row) { return static_cast<std::size_t>(row) * space.cols + col; };
  auto centre = [&](int col, int row) {
    return Eigen::Vector2d(space.origin.x() + (col + 0.5) * cell_size, space.origin.y() + (row + 0.5) * cell_size);
  };

  // The model's tops.
  for (const auto& object : model.objects)
    for (const auto& e : object.extrusions) {
      Eigen::AlignedBox2d b;
      for (const auto& v : e.polygon) b.extend(v);
      const int c0 = std::max(0, static_cast<int>(std::floor((b.min().x() - space.origin.x()) / cell_size)));
      const int c1 = std::min(space.cols - 1, static_cast<int>(std::floor((b.max().x() - space.origin.x()) / cell_size)));
      const int r0 = std::max(0, static_cast<int>(std::floor((b.min().y() - space.origin.y()) / cell_size)));
      const int r1 = std::min(space.rows - 1, static_cast<int>(std::floor((b.max().y() - space.origin.y()) / cell_size)));
      for (int row = r0; row <= r1; ++row)
        for (int col = c0; col <= c1; ++col) {
          float& f = space.floor[index(col, row)];
          if (e.z_top > f && point_in_polygon(e.polygon, centre(col, row))) f = static_cast<float>(e.z_top);
        }
    }

  // Each outline cell's shadow, per camera.
  const double step = 0.5 * cell_size;
  for (int row = 0; row < space.rows; ++row)
    for (int col = 0; col < space.cols; ++col) {
      const double h = space.floor[index(col, row)];
      if (h <= 0.0) continue;
      bool outline = false;
      for (int dr = -1; dr <= 1 && !outline; ++dr)
        for (int dc = -1; dc <= 1 && !outline; ++dc) {
          const int c = col + dc, r = row + dr;
          outline = c < 0 || r < 0 || c >= space.cols || r >= space.rows || space.floor[index(c, r)] < h;
        }
      if (!outline) continue;
      const Eigen::Vector2d q = centre(col, row);
      for (const auto& cam : camera_centres_W) {
        const double above = cam.z() - h;
        if (above < kMinCameraHeight) continue;
        const Eigen::Vector2d away = q - cam.head<2>();
        const double r = away.norm();
        if (r < 1e-9) continue;
        const Eigen::Vector2d dir = away / r;
        const double length = h * r / above;  // where the line through the top meets z = 0
        for (double u = step; u <= length + step; u += step) {
          const Eigen::Vector2d p = q + u * dir;
          const int c = static_cast<int>(std::floor((p.x() - space.origin.x()) / cell_size));
          const int rr = static_cast<int>(std::floor((p.y() - space.origin.y()) / cell_size));
          if (c < 0 || rr < 0 || c >= space.cols || rr >= space.rows) break;
          const double z = std::max(0.0, h * (1.0 - u / length));
          float& t = space.top[index(c, rr)];
          t = std::max(t, static_cast<float>(z));
        }
      }
    }

  space.block_cols = (space.cols + UnseenSpace::kBlock - 1) / UnseenSpace::kBlock;
  const int block_rows = (space.rows + UnseenSpace::kBlock - 1) / UnseenSpace::kBlock;
  space.block_top.assign(static_cast<std::size_t>(space.block_cols) * static_cast<std::size_t>(block_rows), 0.0f);
  for (int row = 0; row < space.rows; ++row)
    for (int col = 0; col < space.cols; ++col) {
      const std::size_t i = index(col, row);
      if (space.top[i] <= space.floor[i]) continue;
      float& b = space.block_top[static_cast<std::size_t>(row / UnseenSpace::kBlock) * space.block_cols +
                                 col / UnseenSpace::kBlock];
      b = std::max(b, space.top[i]);
    }
  return space;
}

}  // namespace graspcell
