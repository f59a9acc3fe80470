#pragma once
/// The paper's surface model: each object a set of extrusions (2D polygons in
/// the world xy plane extruded along z), built from a point cloud (and the
/// left image, when given, for the objects' silhouettes).
#include <vector>

#include <opencv2/core.hpp>

#include "core/params.hpp"
#include "geometry/geometry.hpp"
#include "scene/scene.hpp"

namespace graspcell {

/// A 2D polygon (world xy, m, counter-clockwise) extruded from z_bottom to
/// z_top (world z, m).
struct Extrusion {
  Polygon2 polygon;
  double z_bottom = 0.0;
  double z_top = 0.0;
};

/// One segmented object of the model.
struct ModelObject {
  int id = 0;                         ///< index in SurfaceModel::objects
  std::vector<Extrusion> extrusions;
  Eigen::Vector3d centroid_W = Eigen::Vector3d::Zero(); ///< volume centroid of the extrusions (m)
  double z_top = 0.0;                 ///< highest extrusion top (m)
  /// m: the highest surface seen on it, its kPeakCells-th highest height-map
  /// cell (stray cells above are ignored); >= z_top, whose top layer ends at
  /// the layer's median (a jagged or domed top reaches above that). The
  /// planner keeps the palm above it (docs/criteria.md, Candidates).
  double z_peak = 0.0;
  int point_count = 0;                ///< cloud points assigned to it
};

/// Space above the platform that the cameras could not see into, beyond the
/// model (docs/sensing.md, "Unseen space"): on a world-xy grid, per cell a
/// column from the model's top there (`floor`, 0 off the model) up to `top`,
/// in the shadow of the model's extrusions from at least one camera. What
/// lies there may be anything (a bottle's lower body, a neighbour), so the
/// planner treats it as occupied on the approach (Elimination::UnseenApproach).
struct UnseenSpace {
  double cell_size = 0.0;                            ///< m, > 0 unless empty()
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  ///< world xy of cell (0, 0)'s lower corner (m)
  int cols = 0;                                      ///< cells along x_W
  int rows = 0;                                      ///< cells along y_W
  std::vector<float> floor;  ///< per cell (row-major, y then x): where the unseen column starts (m, world z)
  std::vector<float> top;    ///< per cell: where it ends (m, world z); top <= floor: the column is seen
  /// Per block of kBlock x kBlock cells (row-major): the highest top of a
  /// column with top > floor in it, or 0 (a pre-test: blocks below a box are skipped).
  std::vector<float> block_top;
  static constexpr int kBlock = 8;
  int block_cols = 0;
  bool empty() const { return cols == 0 || rows == 0; }
};

/// The fitted platform plane n·p + d = 0 (n unit, pointing up) and the model.
struct SurfaceModel {
  Eigen::Vector3d platform_normal = Eigen::Vector3d::UnitZ();
  double platform_offset = 0.0;
  std::vector<ModelObject> objects;
  /// Per point of the cloud the model was built from: the id of the object
  /// whose height-map cells it fell in, or -1 (platform, dropped, noise).
  /// Not written to model.json (segmentation.json uses it).
  std::vector<int> point_object;
  /// What the cameras could not see (unseen_space()); empty unless the loop
  /// added it (ModelParams::unseen_space). Not written to model.json.
  UnseenSpace unseen;
};

/// The model seen by the rig's left camera: CV_32S, rig.height x rig.width,
/// per pixel the id of the object whose extrusion (top, bottom and side
/// faces, filled as projected polygons) is seen there, or -1. Extrusions are
/// painted far to near by the camera distance of their top's centroid, so a
/// nearer one hides a farther one (exact for separated objects, a
/// painter's approximation where extrusions overlap in the image).
cv::Mat project_model_labels(const SurfaceModel& model, const CameraRig& rig);

/// Per-point labels (one per cloud point, e.g. SurfaceModel::point_object)
/// as a left-image label map: CV_32S of `size`, each point's label at its
/// pixel (PointCloud::pixel), `none` where no point falls. Throws
/// std::invalid_argument if the cloud has no pixel per point, `labels` is not
/// one per point, or a pixel lies outside `size`.
cv::Mat point_label_image(const std::vector<int>& labels, const PointCloudView& cloud, cv::Size size, int none);

/// The space the cameras at `camera_centres_W` (world, m) could not see into,
/// given the model: the extrusions' tops are painted on a grid of
/// `cell_size` (m, > 0) cells (the highest top whose polygon holds a cell's
/// centre: `floor`), then every cell on an outline (a lower 8-neighbour)
/// casts its column's shadow away from each camera above it: the line from
/// the camera through the cell's top, stepped by half a cell until it meets
/// the platform (z = 0), raises `top` of each cell it crosses to its height
/// there. A column is unseen where top > floor (the union over cameras: a
/// stereo point needs both). The grid covers the model's extrusions and
/// their longest shadow, at most 0.5 m beyond them. Empty for a model without extrusions. Throws
/// std::invalid_argument on a non-positive cell_size.
UnseenSpace unseen_space(const SurfaceModel& model, const std::vector<Eigen::Vector3d>& camera_centres_W,
                         double cell_size);

/// The paper's surface count of an object: per extrusion its polygon's sides
/// plus top and bottom.
int surface_count(const ModelObject& object);

/// Builds the model: fits the platform plane (RANSAC), removes it, segments
/// objects on a height map (connected components split at depth
/// discontinuities), slices each into layers and extrudes each layer's
/// contour polygons. Points inside known obstacles (grown by
/// params.platform_tolerance) are ignored. Deterministic for a given seed.
///
/// Steps (docs/sensing.md has the reasoning):
/// 1. Plane: RANSAC (params.ransac_iterations hypotheses from `seed`) over
///    points with |z_W| < params.plane_search_band inside the footprint,
///    inliers within platform_tolerance / 2, refined by least squares; the
///    plane z_W = 0 if too few candidates. Heights h are distances above it.
/// 2. Points with h < platform_tolerance, outside the footprint +
///    workspace_margin, or inside a grown obstacle are dropped.
/// 3. Height map on world xy, cell_size cells, per cell the median h of its
///    top cluster (points within platform_tolerance below the second highest:
///    a boundary cell's seen-side points do not pull it to mid-wall); a cell is
///    occupied if it holds at least half the median point count of the
///    non-empty cells; empty cells are filled from a 3x3 grey closing.
/// 4. Objects: 4-connected components whose neighbours differ by less than
///    params.discontinuity (ramps joined to cores, touching components merged
///    across small steps); one smaller than min_object_area joins the touching
///    component it shares most boundary with unless it lies lower by
///    discontinuity (a bottle's neck, a rim fragment), else it is dropped.
///    Objects are ordered by their first cell in row-major (y, then x) order.
/// 4a. With `left` (CV_8UC3 BGR, the image the cloud's pixel indices refer
///    to) and params.colour_band > 0: each segment's silhouette in the image
///    is re-drawn by one GrabCut graph cut that may move only pixels within
///    colour_band px of it: point_object follows it. With
///    params.colour_refit (the default), the points it moves off an object
///    are left out and steps 2-6 re-run without them (points it moves onto
///    one stay out of the extrusions either way).
/// 5. Layers of layer_height from the object's top (its n-th highest cell, n
///    the cells of the smallest polygon kept) down to its base (the lowest
///    height in a 2-cell ring around it: the platform, or the object it rests
///    on). Layer k's region: the cells with a point within 0.35 cell of the
///    cell centre reaching the middle of the band (so a cell is in about
///    when its centre is on the surface), closed 3x3. Contours: a hole of at
///    least the smallest polygon's area not covered by other objects (a bore)
///    stays open, the region cut at the hole's middle column into two simple
///    polygons; smaller or covered holes are filled. approxPolyDP with
///    polygon_tolerance for the corners, each edge refitted by least squares,
///    consecutive edges merged where one refitted edge passes within
///    polygon_tolerance of their cells and they turn by at most
///    atan(2 polygon_tolerance / the shorter's length), moved out by 0.3
///    cell, vertices at edge intersections, CCW; polygons under 4
///    cells or min_object_area / 4 are dropped. Consecutive layers whose polygons
///    agree within polygon_tolerance + cell_size are merged (keeping the
///    upper layer's polygons). The top extrusion's z_top is the median height
///    of its top layer's cells; the lowest extrusion reaches down to the base.
/// Throws std::invalid_argument on non-positive sizes in `params`, or a
/// `left` the cloud's pixel indices do not fit.
SurfaceModel build_model(const PointCloudView& cloud, const Platform& platform,
                         const std::vector<ObstacleSpec>& obstacles, const ModelParams& params,
                         std::uint64_t seed, const cv::Mat& left = cv::Mat());

}  // namespace graspcell
