/// build_model: validates the parameters and runs the stages (platform, height map, segmentation, extrusion) in order.
#include "model/model.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "model/model_internal.hpp"

namespace graspcell {
namespace {

/// Throws std::invalid_argument naming every value if a size or count in `p`
/// is out of range.
void validate(const ModelParams& p) {
  if (p.cell_size > 0.0 && p.layer_height > 0.0 && p.platform_tolerance > 0.0 &&
      p.discontinuity > 0.0 && p.polygon_tolerance >= 0.0 && p.min_object_area >= 0.0 &&
      p.plane_search_band > 0.0 && p.ransac_iterations > 0 && p.max_platform_tilt > 0.0)
    return;
  std::ostringstream why;
  why << "build_model: bad model params (cell_size " << p.cell_size << ", layer_height "
      << p.layer_height << ", platform_tolerance " << p.platform_tolerance << ", discontinuity "
      << p.discontinuity << ", polygon_tolerance " << p.polygon_tolerance << ", min_object_area "
      << p.min_object_area << ", plane_search_band " << p.plane_search_band
      << ", ransac_iterations " << p.ransac_iterations << ", max_platform_tilt "
      << p.max_platform_tilt << ")";
  throw std::invalid_argument(why.str());
}

/// Sets model->point_object for the points of `map` from `cell_object` (per
/// row-major cell the object id, or -1). A point in a cell of no object (a
/// seen side's cells just outside the footprint form slivers that are
/// dropped) goes to an object of a neighbouring cell, the first in row-major
/// order.
void assign_points(const model_detail::HeightMap& map, const std::vector<int>& cell_object, SurfaceModel* model) {
  const model_detail::Grid& grid = map.grid;
  const std::vector<int>& point_cell = map.point_cell;
  for (size_t i = 0; i < point_cell.size(); ++i) {
    const int cell = point_cell[i];
    int object = cell_object[static_cast<size_t>(cell)];
    const int r = cell / grid.cols, c = cell % grid.cols;
    for (int nr = std::max(0, r - 1); object < 0 && nr <= std::min(grid.rows - 1, r + 1); ++nr)
      for (int nc = std::max(0, c - 1); object < 0 && nc <= std::min(grid.cols - 1, c + 1); ++nc)
        object = cell_object[static_cast<size_t>(nr) * grid.cols + nc];
    model->point_object[static_cast<size_t>(map.point_index[i])] = object;
  }
}

}  // namespace

SurfaceModel build_model(const PointCloud& cloud, const Platform& platform,
                         const std::vector<ObstacleSpec>& obstacles, const ModelParams& params,
                         std::uint64_t seed) {
  validate(params);
  const model_detail::Workspace workspace{0.5 * platform.size.x() + params.workspace_margin,
                                          0.5 * platform.size.y() + params.workspace_margin};
  const model_detail::Plane plane = model_detail::fit_platform_plane(cloud, workspace, params, seed);
  SurfaceModel model;
  model.platform_normal = plane.n;
  model.platform_offset = plane.d;
  model.point_object.assign(cloud.points_W.size(), -1);

  const std::optional<model_detail::HeightMap> map =
      model_detail::build_height_map(cloud, plane, obstacles, workspace, params);
  if (!map) return model;
  const model_detail::Grid& grid = map->grid;
  std::vector<int> cell_object(static_cast<size_t>(grid.rows) * grid.cols, -1);
  for (const auto& cells : model_detail::segment_components(*map, params)) {
    ModelObject object = model_detail::extrude_object(cells, *map, params);
    if (object.extrusions.empty()) continue;
    object.id = static_cast<int>(model.objects.size());
    for (const auto& q : cells) cell_object[static_cast<size_t>(q.y) * grid.cols + q.x] = object.id;
    model.objects.push_back(std::move(object));
  }
  assign_points(*map, cell_object, &model);
  return model;
}

}  // namespace graspcell
