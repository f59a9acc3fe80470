#pragma once
/// Private to graspcell_model: the stages build_model runs and the plain structs passed between them.
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "model/model.hpp"

namespace graspcell::model_detail {

/// The points build_model considers: |x_W| <= half_x and |y_W| <= half_y, the
/// platform footprint grown by params.workspace_margin (m, world xy).
struct Workspace {
  double half_x = 0.0;  ///< m
  double half_y = 0.0;  ///< m
  bool contains(const Eigen::Vector3d& p_W) const {
    return std::abs(p_W.x()) <= half_x && std::abs(p_W.y()) <= half_y;
  }
};

/// The plane n·p + d = 0 in the world frame, n unit and pointing up (n.z > 0).
struct Plane {
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  double d = 0.0;  ///< m
  /// Signed distance (m) of p_W above the plane.
  double height(const Eigen::Vector3d& p) const { return n.dot(p) + d; }
};

/// A grid cell (row, col) and the height map around the cloud: cell (row,
/// col) covers world x in x0 + [col, col + 1) * cell and y in
/// y0 + [row, row + 1) * cell (m).
struct Grid {
  double x0 = 0.0, y0 = 0.0, cell = 0.0;
  int rows = 0, cols = 0;
  /// World xy (m) of the centre of the cell at fractional (col, row).
  Eigen::Vector2d centre(double col, double row) const {
    return {x0 + (col + 0.5) * cell, y0 + (row + 0.5) * cell};
  }
};

/// The height map of the points kept (steps 2 and 3 of build_model). Heights
/// are distances above the platform plane (m); cells are row-major,
/// cell = row * grid.cols + col.
struct HeightMap {
  Grid grid;
  cv::Mat count;   ///< CV_32S rows x cols: kept points per cell
  cv::Mat height;  ///< CV_32F rows x cols: cell height (m), 0 = unoccupied
  cv::Mat filled;  ///< CV_8U rows x cols: 1 where the height came from the closing
  /// rows * cols + 1 offsets: the points of cell i are
  /// [cell_start[i], cell_start[i + 1]) of central_heights.
  std::vector<int> cell_start;
  /// Per kept point, grouped by cell: its height (m) if it lies within
  /// kCentreFraction (segment.cpp) of its cell centre, else -1.
  std::vector<float> central_heights;
  std::vector<int> point_cell;   ///< per kept point: its row-major cell
  std::vector<int> point_index;  ///< per kept point: its index in the cloud
};

/// Step 1: the platform plane fitted by RANSAC (params.ransac_iterations
/// hypotheses drawn from `seed`) over an evenly strided subset of the points
/// with |z_W| < params.plane_search_band inside `workspace`, refined by two
/// rounds of least squares; the plane z_W = 0 if the data give none.
Plane fit_platform_plane(const PointCloudView& cloud, const Workspace& workspace, const ModelParams& params,
                         std::uint64_t seed);

/// True if p_W (world, m) lies inside one of `obstacles` grown by `grow` (m)
/// on every side (a mesh or compound shape by its vertices' bounding box).
bool inside_any_obstacle(const std::vector<ObstacleSpec>& obstacles, const Eigen::Vector3d& p_W, double grow);

/// Step 2: the cloud's points above the platform, binned on the height
/// map's grid. Per kept point (in cloud order) its cloud index, row-major
/// cell, height above the plane (m) and whether it lies within
/// kCentreFraction (segment.cpp) of its cell centre.
struct KeptPoints {
  Grid grid;
  std::vector<int> index;
  std::vector<int> cell;
  std::vector<float> height;
  std::vector<std::uint8_t> central;

  void reserve(size_t n) {
    index.reserve(n);
    cell.reserve(n);
    height.reserve(n);
    central.reserve(n);
  }
  void push_back(int point_index, int point_cell, float point_height, bool point_central) {
    index.push_back(point_index);
    cell.push_back(point_cell);
    height.push_back(point_height);
    central.push_back(point_central);
  }
  /// Appends point k of `from`.
  void push_back(const KeptPoints& from, size_t k) { push_back(from.index[k], from.cell[k], from.height[k], from.central[k] != 0); }
  /// Appends all of `from`'s points.
  void append(const KeptPoints& from) {
    index.insert(index.end(), from.index.begin(), from.index.end());
    cell.insert(cell.end(), from.cell.begin(), from.cell.end());
    height.insert(height.end(), from.height.begin(), from.height.end());
    central.insert(central.end(), from.central.begin(), from.central.end());
  }
};

/// Step 2: drops the points outside `workspace`, below
/// params.platform_tolerance above `plane` or inside an obstacle grown by
/// platform_tolerance, and bins the rest on a params.cell_size grid over
/// `workspace`.
KeptPoints keep_points(const PointCloudView& cloud, const Plane& plane, const std::vector<ObstacleSpec>& obstacles,
                       const Workspace& workspace, const ModelParams& params);

/// Step 3: rasterises `kept` (per cell the median of its top cluster,
/// sparse cells emptied, holes filled by a 3x3 closing), without the points
/// of cloud index i where `left_out[i]` is set (when it is not empty).
/// Nothing if no point remains.
std::optional<HeightMap> build_height_map(const KeptPoints& kept, const ModelParams& params,
                                          const std::vector<bool>& left_out = {});

/// Step 4: the objects' cells (col, row) of `map`, split at depth
/// discontinuities of params.discontinuity (m), small fragments merged into
/// the neighbour they share most boundary with and slender walls into the
/// one lower segment they stand on; ordered by their first cell
/// in row-major order. Components may still be smaller than
/// params.min_object_area.
std::vector<std::vector<cv::Point>> segment_components(const HeightMap& map, const ModelParams& params);

/// Steps 5 and 6: the object of the component `cells` (col, row) of `map`:
/// its extrusions (world frame, m), volume centroid, z_top and point count;
/// no extrusions if it is smaller than params.min_object_area or no layer
/// holds a polygon. The id is left to the caller.
ModelObject extrude_object(const std::vector<cv::Point>& cells, const HeightMap& map, const ModelParams& params);

/// Step 4a: per object (ids 0 .. objects - 1 of `point_object`, -1 none),
/// its silhouette in `left` (CV_8UC3 BGR, the image the cloud's pixel
/// indices refer to) re-drawn by one GrabCut graph cut whose pixels are
/// free only within params.colour_band px of it, inside and out (colour
/// models: Gaussian mixtures of the pixels up to 4 px beyond that band on
/// each side, in Lab with the lightness weighted 1/4). Object pixels may go
/// to no object (-1); pixels of no object may join it (the first object in
/// id order wins). The band is at most half the object's deepest inside
/// distance; an object with under 20 colour samples a side, or of which the
/// cut would keep less than half, is left as it was. Returns the new label
/// per cloud point. Throws
/// std::invalid_argument if the cloud's pixels do not index `left`.
std::vector<int> refine_silhouettes(const PointCloudView& cloud, const cv::Mat& left, const std::vector<int>& point_object,
                                    int objects, const ModelParams& params);

}  // namespace graspcell::model_detail
