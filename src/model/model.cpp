/// build_model: validates the parameters and runs the stages (platform, height map, segmentation, extrusion) in order.
#include "model/model.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include <opencv2/core/utility.hpp>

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

/// Per point of `map` its object from `cell_object` (per row-major cell the
/// object id, or -1) into `point_object` (per cloud point). A point in a
/// cell of no object (a seen side's cells just outside the footprint form
/// slivers that are dropped) goes to an object of a neighbouring cell, the
/// first in row-major order.
void assign_points(const model_detail::HeightMap& map, const std::vector<int>& cell_object,
                   std::vector<int>* point_object) {
  const model_detail::Grid& grid = map.grid;
  const std::vector<int>& point_cell = map.point_cell;
  for (size_t i = 0; i < point_cell.size(); ++i) {
    const int cell = point_cell[i];
    int object = cell_object[static_cast<size_t>(cell)];
    const int r = cell / grid.cols, c = cell % grid.cols;
    for (int nr = std::max(0, r - 1); object < 0 && nr <= std::min(grid.rows - 1, r + 1); ++nr)
      for (int nc = std::max(0, c - 1); object < 0 && nc <= std::min(grid.cols - 1, c + 1); ++nc)
        object = cell_object[static_cast<size_t>(nr) * grid.cols + nc];
    (*point_object)[static_cast<size_t>(map.point_index[i])] = object;
  }
}

/// Steps 4-6 on `map`: appends the objects (ids in order) to `model` and
/// labels the map's points with them.
void extrude_objects(const model_detail::HeightMap& map, const ModelParams& params, SurfaceModel* model) {
  const model_detail::Grid& grid = map.grid;
  std::vector<int> cell_object(static_cast<size_t>(grid.rows) * grid.cols, -1);
  const std::vector<std::vector<cv::Point>> components = model_detail::segment_components(map, params);
  // Extruded side by side, numbered in component order.
  std::vector<ModelObject> extruded(components.size());
  cv::parallel_for_(cv::Range(0, static_cast<int>(components.size())), [&](const cv::Range& range) {
    for (int k = range.start; k < range.end; ++k)
      extruded[static_cast<size_t>(k)] = model_detail::extrude_object(components[static_cast<size_t>(k)], map, params);
  });
  for (size_t k = 0; k < components.size(); ++k) {
    ModelObject& object = extruded[k];
    if (object.extrusions.empty()) continue;
    object.id = static_cast<int>(model->objects.size());
    for (const auto& q : components[k]) cell_object[static_cast<size_t>(q.y) * grid.cols + q.x] = object.id;
    model->objects.push_back(std::move(object));
  }
  assign_points(map, cell_object, &model->point_object);
}

/// Per object of the first model, the second model's object that most of
/// the points `refined` (per point, -1 none) gives it were assigned to
/// through the second height map, or -1 if none was.
std::vector<int> heirs(const std::vector<int>& refined, size_t first_objects, const SurfaceModel& second) {
  std::vector<std::vector<int>> votes(first_objects, std::vector<int>(second.objects.size(), 0));
  for (size_t i = 0; i < refined.size(); ++i)
    if (refined[i] >= 0 && second.point_object[i] >= 0)
      ++votes[static_cast<size_t>(refined[i])][static_cast<size_t>(second.point_object[i])];
  std::vector<int> heir(first_objects, -1);
  for (size_t k = 0; k < first_objects; ++k) {
    const auto best = std::max_element(votes[k].begin(), votes[k].end());
    if (best != votes[k].end() && *best > 0) heir[k] = static_cast<int>(best - votes[k].begin());
  }
  return heir;
}

}  // namespace

SurfaceModel build_model(const PointCloudView& cloud, const Platform& platform,
                         const std::vector<ObstacleSpec>& obstacles, const ModelParams& params,
                         std::uint64_t seed, const cv::Mat& left) {
  validate(params);
  const model_detail::Workspace workspace{0.5 * platform.size.x() + params.workspace_margin,
                                          0.5 * platform.size.y() + params.workspace_margin};
  const model_detail::Plane plane = model_detail::fit_platform_plane(cloud, workspace, params, seed);
  SurfaceModel model;
  model.platform_normal = plane.n;
  model.platform_offset = plane.d;
  model.point_object.assign(cloud.points_W.size(), -1);

  const model_detail::KeptPoints kept = model_detail::keep_points(cloud, plane, obstacles, workspace, params);
  const std::optional<model_detail::HeightMap> map = model_detail::build_height_map(kept, params);
  if (!map) return model;
  extrude_objects(*map, params, &model);
  if (left.empty() || params.colour_band == 0 || model.objects.empty()) return model;

  // Step 4a: silhouettes by colour. With colour_refit the model is re-built
  // without the points the graph cut moved off their object; an object that
  // the re-built model loses keeps its first labels and points.
  std::vector<int> refined = model_detail::refine_silhouettes(
      cloud, left, model.point_object, static_cast<int>(model.objects.size()), params);
  const auto left_out_points = [&] {
    std::vector<bool> out(refined.size(), false);
    for (size_t i = 0; i < refined.size(); ++i) out[i] = model.point_object[i] >= 0 && refined[i] < 0;
    return out;
  };
  std::vector<bool> left_out = left_out_points();
  if (!params.colour_refit || std::find(left_out.begin(), left_out.end(), true) == left_out.end()) {
    model.point_object = refined;
    return model;
  }
  SurfaceModel second;
  std::vector<int> heir;
  for (int attempt = 0; attempt < 2; ++attempt) {
    second = SurfaceModel{};
    second.platform_normal = plane.n;
    second.platform_offset = plane.d;
    second.point_object.assign(cloud.points_W.size(), -1);
    const std::optional<model_detail::HeightMap> second_map = model_detail::build_height_map(kept, params, left_out);
    if (second_map) extrude_objects(*second_map, params, &second);
    heir = heirs(refined, model.objects.size(), second);
    if (std::find(heir.begin(), heir.end(), -1) == heir.end()) break;
    for (size_t i = 0; i < refined.size(); ++i) {
      const int first = model.point_object[i], now = refined[i];
      if ((first >= 0 && heir[static_cast<size_t>(first)] < 0) || (now >= 0 && heir[static_cast<size_t>(now)] < 0))
        refined[i] = first;
    }
    left_out = left_out_points();
  }
  for (size_t i = 0; i < refined.size(); ++i)
    second.point_object[i] = refined[i] >= 0 ? heir[static_cast<size_t>(refined[i])] : -1;
  return second;
}

}  // namespace graspcell
