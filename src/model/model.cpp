#include "model/model.hpp"

#include <algorithm>
#include <map>
#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <opencv2/imgproc.hpp>

namespace graspcell {
namespace {

/// Candidate points scored per RANSAC hypothesis (a fixed, evenly strided subset).
constexpr size_t kRansacScoreSubset = 4000;
/// Platform candidates kept for RANSAC and the least-squares refit (an evenly
/// strided subset of the points near z_W = 0): 20k points fix a plane far
/// better than the stereo noise, at a tenth of the cost of all of them.
constexpr size_t kPlaneCandidates = 20000;
/// A cell is in a layer if its surface reaches this fraction of the band
/// below the band's top (1 = the band bottom): low enough that measurement
/// noise of a flat top (about 1 mm) keeps every cell of it in the top layer.
constexpr double kLevelFraction = 0.75;
/// Layer polygons smaller than this many cells, or than this fraction of
/// params.min_object_area, are dropped (raster debris, stereo outlier patches).
constexpr double kMinPolygonCells = 4.0;
constexpr double kMinPolygonObjectFraction = 0.25;
/// A point speaks for its cell's layer membership only if it lies within this
/// fraction of a cell (Chebyshev) of the cell centre: a cell is then in a
/// layer about when its centre is on the surface, and the points of a side
/// face lying on a cell boundary do not claim the cell beyond it.
constexpr double kCentreFraction = 0.35;
/// Outward shift (cells) of a polygon edge from the centres of its boundary
/// cells. A boundary cell is in when a point of its central square
/// (kCentreFraction) is on the surface: with dense points its centre would lie
/// 0.15 cell inside the edge on average, with the 1.2 mm point spacing of a
/// 0.7 m view (about one point per central square) further in. Half a cell
/// (the cells' squares) grew every footprint by ~0.5 px in the image, a few
/// percent of IoU on the 30 px objects of generated scenes; 0.3 keeps the
/// synthetic boxes' areas within 5 % (0.25 does not: they shrink).
constexpr double kEdgeOffset = 0.3;
/// Cells beyond a boundary between two segments, on either side, whose
/// heights are compared: a stereo edge ramps over about a matching block
/// (5 px, ~3 cells at 0.7 m).
constexpr int kEdgeRadius = 3;
/// Height-map slope (dimensionless, dz per dx; 1 = 45 degrees) above which a
/// cell is a rim or a ramp rather than a surface a segment grows over.
constexpr double kSteepSlope = 1.0;
/// Ring (cells) around an object searched for the surface it rests on.
constexpr int kBaseRingCells = 2;

/// The plane n·p + d = 0, n unit and pointing up (n.z > 0).
struct Plane {
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  double d = 0.0;
  double height(const Eigen::Vector3d& p) const { return n.dot(p) + d; }
};

/// Least-squares plane (smallest principal axis) of the points with
/// |height| < threshold under `plane`, from their first and second moments;
/// false if degenerate.
bool refit_plane(const std::vector<Eigen::Vector3f>& points, const Plane& plane, double threshold, Plane* refined) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
  size_t count = 0;
  for (const auto& pf : points) {
    const Eigen::Vector3d p = pf.cast<double>();
    if (std::abs(plane.height(p)) >= threshold) continue;
    sum += p;
    outer += p * p.transpose();
    ++count;
  }
  if (count < 3) return false;
  const Eigen::Vector3d mean = sum / static_cast<double>(count);
  const Eigen::Matrix3d scatter = outer - static_cast<double>(count) * mean * mean.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(scatter);
  Eigen::Vector3d n = solver.eigenvectors().col(0);
  if (n.z() < 0.0) n = -n;
  if (!(n.z() > 0.0)) return false;
  refined->n = n;
  refined->d = -n.dot(mean);
  return true;
}

/// `candidates`: an evenly strided subset (at most kPlaneCandidates) of the
/// points near z_W = 0.
Plane fit_platform(const std::vector<Eigen::Vector3f>& candidates, const ModelParams& params,
                   std::uint64_t seed) {
  Plane best;  // z_W = 0 unless the data say otherwise
  if (candidates.size() < 3) return best;
  const double threshold = 0.5 * params.platform_tolerance;
  const double min_nz = std::cos(params.max_platform_tilt);
  const size_t stride = std::max<size_t>(1, candidates.size() / kRansacScoreSubset);

  std::mt19937_64 rng(seed);
  const auto pick = [&]() { return candidates[static_cast<size_t>(rng() % candidates.size())].cast<double>(); };
  size_t best_count = 0;
  bool found = false;
  for (int it = 0; it < params.ransac_iterations; ++it) {
    const Eigen::Vector3d a = pick(), b = pick(), c = pick();
    Eigen::Vector3d n = (b - a).cross(c - a);
    const double norm = n.norm();
    if (norm < 1e-12) continue;
    n /= norm;
    if (n.z() < 0.0) n = -n;
    if (n.z() < min_nz) continue;
    const Plane hypothesis{n, -n.dot(a)};
    size_t count = 0;
    for (size_t i = 0; i < candidates.size(); i += stride)
      if (std::abs(hypothesis.height(candidates[i].cast<double>())) < threshold) ++count;
    if (count > best_count) {
      best_count = count;
      best = hypothesis;
      found = true;
    }
  }
  if (!found) return Plane{};
  // Two rounds of least squares on the inliers of the current estimate.
  for (int round = 0; round < 2; ++round) {
    Plane refined;
    if (!refit_plane(candidates, best, threshold, &refined) || refined.n.z() < min_nz) break;
    best = refined;
  }
  return best;
}

bool inside_obstacle(const ObstacleSpec& obstacle, const Eigen::Vector3d& p_W, double grow) {
  const Eigen::Vector3d p_O = obstacle.X_WO.inverse() * p_W;
  const ShapeSpec& s = obstacle.shape;
  switch (s.kind) {
    case ShapeKind::Box:
      return (p_O.cwiseAbs() - (0.5 * s.size + Eigen::Vector3d::Constant(grow))).maxCoeff() <= 0.0;
    case ShapeKind::Cylinder:
      return p_O.head<2>().norm() <= s.radius + grow && std::abs(p_O.z()) <= 0.5 * s.height + grow;
    case ShapeKind::Mesh:
    case ShapeKind::Compound: {  // bounding box of the surface (obstacles are boxes or cylinders when loaded)
      if (s.mesh.vertices.empty()) return false;
      Eigen::Vector3d lo = s.mesh.vertices.front(), hi = lo;
      for (const auto& v : s.mesh.vertices) {
        lo = lo.cwiseMin(v);
        hi = hi.cwiseMax(v);
      }
      const Eigen::Vector3d g = Eigen::Vector3d::Constant(grow);
      return ((p_O - (lo - g)).minCoeff() >= 0.0) && (((hi + g) - p_O).minCoeff() >= 0.0);
    }
  }
  return false;
}

/// Max distance from the vertices of `a` to the boundary of `b` (m).
double vertex_to_boundary(const Polygon2& a, const Polygon2& b) {
  double worst = 0.0;
  for (const auto& p : a) {
    double nearest = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < b.size(); ++i)
      nearest = std::min(nearest, point_segment_distance(p, b[i], b[(i + 1) % b.size()]));
    worst = std::max(worst, nearest);
  }
  return worst;
}

double hausdorff(const Polygon2& a, const Polygon2& b) {
  return std::max(vertex_to_boundary(a, b), vertex_to_boundary(b, a));
}

/// True if the two polygon sets match one to one within `tol` (m).
bool same_polygons(const std::vector<Polygon2>& a, const std::vector<Polygon2>& b, double tol) {
  if (a.size() != b.size()) return false;
  std::vector<bool> used(b.size(), false);
  for (const auto& pa : a) {
    bool matched = false;
    for (size_t j = 0; j < b.size() && !matched; ++j) {
      if (used[j] || hausdorff(pa, b[j]) > tol) continue;
      used[j] = true;
      matched = true;
    }
    if (!matched) return false;
  }
  return true;
}

/// A grid cell (row, col) and the height map around the cloud.
struct Grid {
  double x0 = 0.0, y0 = 0.0, cell = 0.0;
  int rows = 0, cols = 0;
  Eigen::Vector2d centre(double col, double row) const {
    return {x0 + (col + 0.5) * cell, y0 + (row + 0.5) * cell};
  }
};

/// A directed line through `point` along unit `dir` (world xy, m).
struct Line {
  Eigen::Vector2d point;
  Eigen::Vector2d dir;
  Eigen::Vector2d start;  ///< the simplified edge's first corner (m)
  double length = 0.0;    ///< of the simplified edge it came from (m)
};

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

/// Intersection of two lines; false if nearly parallel (under ~10 degrees).
bool intersect(const Line& a, const Line& b, Eigen::Vector2d* p) {
  const double denominator = cross2(a.dir, b.dir);
  if (std::abs(denominator) < 0.17) return false;
  *p = a.point + a.dir * (cross2(b.point - a.point, b.dir) / denominator);
  return true;
}

/// Least-squares line through the points, directed from `from` towards `to`.
Line fit_line(const std::vector<Eigen::Vector2d>& points, const Eigen::Vector2d& from,
              const Eigen::Vector2d& to) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const auto& p : points) scatter += (p - mean) * (p - mean).transpose();
  Eigen::Vector2d dir = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(scatter).eigenvectors().col(1);
  const Eigen::Vector2d chord = to - from;
  if (points.size() < 4 || chord.norm() < 1e-12) {
    // Too few samples for a stable fit: the chord itself.
    mean = 0.5 * (from + to);
    dir = chord.norm() > 1e-12 ? Eigen::Vector2d(chord.normalized()) : Eigen::Vector2d::UnitX();
  }
  if (dir.dot(chord) < 0.0) dir = -dir;
  return {mean, dir, from, chord.norm()};
}

/// Polygon of one contour: approxPolyDP picks the corners, each simplified
/// edge is refitted by least squares to the contour cells it spans, moved
/// outward by kEdgeOffset cells (contour points are boundary cell centres), and
/// consecutive edges intersect in the vertices. A short edge between two long
/// ones (a corner clipped by the raster) is replaced by the long edges'
/// intersection. World xy, CCW.
Polygon2 contour_polygon(const std::vector<cv::Point>& contour, const Grid& grid,
                         const ModelParams& params) {
  std::vector<cv::Point> approx;
  cv::approxPolyDP(contour, approx, params.polygon_tolerance / grid.cell, true);
  if (approx.size() < 3) return {};
  // approxPolyDP returns a cyclic subsequence of the contour: recover the indices.
  const size_t m = contour.size();
  const auto first = std::find(contour.begin(), contour.end(), approx[0]);
  if (first == contour.end()) return {};
  std::vector<size_t> index;
  const size_t start = static_cast<size_t>(first - contour.begin());
  for (size_t j = 0, k = 0; j < m && k < approx.size(); ++j)
    if (contour[(start + j) % m] == approx[k]) {
      index.push_back((start + j) % m);
      ++k;
    }
  if (index.size() != approx.size()) return {};

  const size_t n = approx.size();
  std::vector<Eigen::Vector2d> corner(n);
  for (size_t k = 0; k < n; ++k) corner[k] = grid.centre(approx[k].x, approx[k].y);
  std::vector<Line> lines;
  for (size_t k = 0; k < n; ++k) {
    const size_t begin = index[k], end = index[(k + 1) % n];
    std::vector<Eigen::Vector2d> samples;
    // Interior contour points of the edge, its corners excluded.
    for (size_t i = (begin + 1) % m; i != end; i = (i + 1) % m)
      samples.push_back(grid.centre(contour[i].x, contour[i].y));
    lines.push_back(fit_line(samples, corner[k], corner[(k + 1) % n]));
  }
  if (signed_area(Polygon2(corner.begin(), corner.end())) < 0.0) {
    // Reverse to CCW: line k becomes line n-1-k, running from its old end.
    std::reverse(lines.begin(), lines.end());
    for (size_t k = 0; k < n; ++k) {
      lines[k].dir = -lines[k].dir;
      lines[k].start = corner[(n - k) % n];
    }
  }
  // For CCW, the outward normal of direction t is (t.y, -t.x).
  for (auto& l : lines) l.point += kEdgeOffset * grid.cell * Eigen::Vector2d(l.dir.y(), -l.dir.x());

  // Drop short edges flanked by long ones when the long ones meet nearby.
  const double short_edge = 2.0 * (params.polygon_tolerance + grid.cell);
  for (bool changed = true; changed && lines.size() > 3;) {
    changed = false;
    for (size_t k = 0; k < lines.size() && lines.size() > 3; ++k) {
      const Line& prev = lines[(k + lines.size() - 1) % lines.size()];
      const Line& next = lines[(k + 1) % lines.size()];
      if (lines[k].length >= short_edge || prev.length < 2.0 * short_edge ||
          next.length < 2.0 * short_edge)
        continue;
      Eigen::Vector2d p;
      if (!intersect(prev, next, &p) || (p - lines[k].point).norm() > short_edge) continue;
      lines.erase(lines.begin() + static_cast<long>(k));
      changed = true;
    }
  }
  Polygon2 polygon;
  for (size_t k = 0; k < lines.size(); ++k) {
    const Line& prev = lines[(k + lines.size() - 1) % lines.size()];
    Eigen::Vector2d p;
    // Nearly parallel neighbours (or a far-away meeting point): the corner
    // itself, moved outward by kEdgeOffset cells.
    const Eigen::Vector2d outward = Eigen::Vector2d(prev.dir.y() + lines[k].dir.y(),
                                                    -prev.dir.x() - lines[k].dir.x());
    const Eigen::Vector2d fallback =
        lines[k].start + kEdgeOffset * grid.cell * (outward.norm() > 1e-9 ? Eigen::Vector2d(outward.normalized())
                                                                  : Eigen::Vector2d::Zero());
    if (!intersect(prev, lines[k], &p) || (p - lines[k].start).norm() > short_edge) p = fallback;
    polygon.push_back(p);
  }
  // Final pass: drop vertices within polygon_tolerance of their neighbours'
  // chord (small steps left by the raster), the closest first.
  while (polygon.size() > 3) {
    size_t worst = 0;
    double smallest = std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < polygon.size(); ++k) {
      const size_t m = polygon.size();
      const double d = point_segment_distance(polygon[k], polygon[(k + m - 1) % m], polygon[(k + 1) % m]);
      if (d < smallest) {
        smallest = d;
        worst = k;
      }
    }
    if (smallest >= params.polygon_tolerance) break;
    polygon.erase(polygon.begin() + static_cast<long>(worst));
  }
  if (signed_area(polygon) < 0.0) return {};
  return polygon;
}

/// Appends to `contours` the outer contours of the cells set in `mask`
/// (CV_8U, zero border, crop offset `offset`). A hole of at least
/// `min_hole_cells` cells (a tube's bore, seen from above) cannot be one
/// extrusion's polygon: the mask is cut at the hole's middle column into a
/// left and a right part, each traced on its own, so the hole stays open and
/// the two polygons meet along the cut. Smaller holes, and holes mostly
/// covered by `foreign` (CV_8U, same crop: cells of other objects, such as
/// one standing on this object, which hides this one's top), are filled.
void outer_contours(const cv::Mat& mask, const cv::Mat& foreign, const cv::Point& offset, double min_hole_cells,
                    int depth, std::vector<std::vector<cv::Point>>* contours) {
  std::vector<std::vector<cv::Point>> found;
  std::vector<cv::Vec4i> hierarchy;
  cv::findContours(mask.clone(), found, hierarchy, cv::RETR_CCOMP, cv::CHAIN_APPROX_NONE, offset);
  constexpr int kMaxCuts = 4;  // per layer; more holes than that are filled
  for (size_t i = 0; i < found.size() && depth < kMaxCuts; ++i) {
    if (hierarchy[i][3] < 0 || cv::contourArea(found[i]) < min_hole_cells) continue;
    const cv::Rect hole = cv::boundingRect(found[i]);
    cv::Mat inside = cv::Mat::zeros(mask.size(), CV_8U);
    cv::drawContours(inside, found, static_cast<int>(i), cv::Scalar(1), cv::FILLED, cv::LINE_8, cv::noArray(),
                     0, -offset);
    const int hole_cells = cv::countNonZero(inside & (mask == 0));
    if (2 * cv::countNonZero(inside & (mask == 0) & foreign) > hole_cells) continue;
    const int cut = hole.x - offset.x + hole.width / 2;
    cv::Mat left = mask.clone(), right = mask.clone();
    left.colRange(cut, left.cols).setTo(0);
    right.colRange(0, cut).setTo(0);
    outer_contours(left, foreign, offset, min_hole_cells, depth + 1, contours);
    outer_contours(right, foreign, offset, min_hole_cells, depth + 1, contours);
    return;
  }
  for (size_t i = 0; i < found.size(); ++i)
    if (hierarchy[i][3] < 0) contours->push_back(std::move(found[i]));
}

/// Polygons of the cells set in `region` (CV_8U, grid-sized) within `box`:
/// world frame, CCW, bounding the cells' squares; large holes not covered by
/// `foreign` (CV_8U, grid-sized: other objects' cells) kept open by cutting
/// (outer_contours).
std::vector<Polygon2> layer_polygons(const cv::Mat& region, const cv::Mat& foreign, const cv::Rect& box,
                                     const Grid& grid, const ModelParams& params) {
  // One cell of zero padding so contours never touch the crop's border.
  const cv::Rect padded(box.x - 1, box.y - 1, box.width + 2, box.height + 2);
  cv::Mat crop = cv::Mat::zeros(padded.size(), CV_8U);
  region(box).copyTo(crop(cv::Rect(1, 1, box.width, box.height)));
  const double min_area = std::max(kMinPolygonCells * grid.cell * grid.cell,
                                   kMinPolygonObjectFraction * params.min_object_area);
  cv::Mat foreign_crop = cv::Mat::zeros(padded.size(), CV_8U);
  foreign(box).copyTo(foreign_crop(cv::Rect(1, 1, box.width, box.height)));
  std::vector<std::vector<cv::Point>> contours;
  outer_contours(crop, foreign_crop, padded.tl(), min_area / (grid.cell * grid.cell), 0, &contours);

  std::vector<Polygon2> polygons;
  for (const auto& contour : contours) {
    Polygon2 polygon = contour_polygon(contour, grid, params);
    if (polygon.size() < 3 || signed_area(polygon) < min_area) continue;
    polygons.push_back(std::move(polygon));
  }
  return polygons;
}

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

}  // namespace

SurfaceModel build_model(const PointCloud& cloud, const Platform& platform,
                         const std::vector<ObstacleSpec>& obstacles, const ModelParams& params,
                         std::uint64_t seed) {
  validate(params);
  const double half_x = 0.5 * platform.size.x() + params.workspace_margin;
  const double half_y = 0.5 * platform.size.y() + params.workspace_margin;
  const auto in_workspace = [&](const Eigen::Vector3d& p) {
    return std::abs(p.x()) <= half_x && std::abs(p.y()) <= half_y;
  };

  // (1) Platform plane.
  std::vector<Eigen::Vector3f> candidates;
  {
    size_t near_plane = 0;
    const auto is_candidate = [&](const Eigen::Vector3f& p) {
      return std::abs(p.z()) < params.plane_search_band && in_workspace(p.cast<double>());
    };
    for (const auto& p : cloud.points_W) near_plane += is_candidate(p) ? 1 : 0;
    const size_t keep_every = std::max<size_t>(1, (near_plane + kPlaneCandidates - 1) / kPlaneCandidates);
    candidates.reserve(near_plane / keep_every + 1);
    size_t seen = 0;
    for (const auto& p : cloud.points_W)
      if (is_candidate(p) && seen++ % keep_every == 0) candidates.push_back(p);
  }
  const Plane plane = fit_platform(candidates, params, seed);
  SurfaceModel model;
  model.platform_normal = plane.n;
  model.platform_offset = plane.d;
  model.point_object.assign(cloud.points_W.size(), -1);

  // (2)+(3) Filter, then rasterise: per cell the point count and median height.
  Grid grid;
  grid.cell = params.cell_size;
  grid.x0 = -half_x;
  grid.y0 = -half_y;
  grid.cols = std::max(1, static_cast<int>(std::ceil(2.0 * half_x / grid.cell)));
  grid.rows = std::max(1, static_cast<int>(std::ceil(2.0 * half_y / grid.cell)));
  cv::Mat count = cv::Mat::zeros(grid.rows, grid.cols, CV_32S);
  cv::Mat height = cv::Mat::zeros(grid.rows, grid.cols, CV_32F);
  std::vector<int> point_cell;    // row-major cell of each kept point
  std::vector<float> point_height;
  std::vector<bool> point_central;  // within kCentreFraction of its cell centre
  std::vector<int> point_index;     // in the cloud
  point_cell.reserve(cloud.points_W.size());
  point_height.reserve(cloud.points_W.size());
  point_central.reserve(cloud.points_W.size());
  point_index.reserve(cloud.points_W.size());
  for (size_t index = 0; index < cloud.points_W.size(); ++index) {
    const Eigen::Vector3d p = cloud.points_W[index].cast<double>();
    if (!p.allFinite() || !in_workspace(p)) continue;
    const double h = plane.height(p);
    if (h < params.platform_tolerance) continue;
    bool blocked = false;
    for (const auto& obstacle : obstacles)
      if (inside_obstacle(obstacle, p, params.platform_tolerance)) {
        blocked = true;
        break;
      }
    if (blocked) continue;
    const double fx = (p.x() - grid.x0) / grid.cell, fy = (p.y() - grid.y0) / grid.cell;
    const int col = std::clamp(static_cast<int>(fx), 0, grid.cols - 1);
    const int row = std::clamp(static_cast<int>(fy), 0, grid.rows - 1);
    point_central.push_back(std::max(std::abs(fx - col - 0.5), std::abs(fy - row - 0.5)) <= kCentreFraction);
    count.at<int>(row, col) += 1;
    point_cell.push_back(row * grid.cols + col);
    point_height.push_back(static_cast<float>(h));
    point_index.push_back(static_cast<int>(index));
  }
  std::vector<int> counts;
  for (int r = 0; r < grid.rows; ++r)
    for (int c = 0; c < grid.cols; ++c)
      if (count.at<int>(r, c) > 0) counts.push_back(count.at<int>(r, c));
  if (counts.empty()) return model;
  std::nth_element(counts.begin(), counts.begin() + counts.size() / 2, counts.end());
  const int median_count = counts[counts.size() / 2];
  // Heights of the points of each cell, grouped by cell (counting sort).
  std::vector<int> cell_start(static_cast<size_t>(grid.rows) * grid.cols + 1, 0);
  for (int c : point_cell) ++cell_start[static_cast<size_t>(c) + 1];
  for (size_t i = 1; i < cell_start.size(); ++i) cell_start[i] += cell_start[i - 1];
  std::vector<float> heights_by_cell(point_height.size());
  std::vector<float> central_heights(point_height.size(), -1.0f);  // -1: not central
  {
    std::vector<int> next(cell_start.begin(), cell_start.end() - 1);
    for (size_t i = 0; i < point_cell.size(); ++i) {
      const int slot = next[point_cell[i]]++;
      heights_by_cell[slot] = point_height[i];
      if (point_central[i]) central_heights[slot] = point_height[i];
    }
  }
  // Cell height: the median of the cell's top cluster, its points within
  // platform_tolerance below the second highest. A cell on a footprint's
  // boundary mixes the top with the seen side face below it (a 60 mm wall
  // seen at 0.25 rad puts a dozen points in one cell beside three of the top):
  // the plain median gave such cells mid-wall heights, which split thin rims
  // (tubes, broken cylinders) into fragments at false discontinuities. The
  // second highest ignores a single stereo outlier; a cell all on one surface
  // keeps about its plain median.
  for (int r = 0; r < grid.rows; ++r)
    for (int c = 0; c < grid.cols; ++c) {
      const size_t cell = static_cast<size_t>(r) * grid.cols + c;
      const auto begin = heights_by_cell.begin() + cell_start[cell];
      const auto end = heights_by_cell.begin() + cell_start[cell + 1];
      if (begin == end) continue;
      std::sort(begin, end, std::greater<float>());
      const float anchor = end - begin >= 2 ? begin[1] : begin[0];
      const auto cluster_end = std::partition_point(
          begin, end, [&](float h) { return h >= anchor - static_cast<float>(params.platform_tolerance); });
      height.at<float>(r, c) = begin[(cluster_end - begin - 1) / 2];
    }
  cv::Mat filled = cv::Mat::zeros(grid.rows, grid.cols, CV_8U);  // height from the closing
  for (int r = 0; r < grid.rows; ++r)
    for (int c = 0; c < grid.cols; ++c)
      if (2 * count.at<int>(r, c) < median_count) height.at<float>(r, c) = 0.0f;
  {
    cv::Mat closed;
    const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3));
    cv::morphologyEx(height, closed, cv::MORPH_CLOSE, kernel);
    for (int r = 0; r < grid.rows; ++r)
      for (int c = 0; c < grid.cols; ++c)
        if (height.at<float>(r, c) == 0.0f && closed.at<float>(r, c) >= params.platform_tolerance) {
          height.at<float>(r, c) = closed.at<float>(r, c);
          filled.at<std::uint8_t>(r, c) = 1;
        }
  }

  // (4) Segmentation: 4-connected, split where heights jump. A stereo edge
  // is a ramp over a few cells (the matching windows smooth it) whose single
  // steps may each stay under `discontinuity`. So: (a) cores: components of
  // the cells no steeper than kSteepSlope, neighbours joined when their
  // heights differ by less than `discontinuity`; (b) the steep cells (ramps,
  // rims, seen sides) join the core they touch first (breadth first, the same
  // height rule); (c) steep cells no core reached (a thin object that is all
  // rim) form components by the plain rule; (d) touching components merge
  // when, across their shared boundary, the heights kEdgeRadius cells beyond
  // it on either side differ by less than `discontinuity` (the median over
  // the boundary): a small step within one object is no ramp between two.
  const auto occupied = [&](const cv::Point& p) {
    return p.x >= 0 && p.y >= 0 && p.x < grid.cols && p.y < grid.rows && height.at<float>(p.y, p.x) > 0.0f;
  };
  cv::Mat steep;
  {
    cv::Mat gx, gy;
    cv::Sobel(height, gx, CV_32F, 1, 0, 3, 1.0 / 8.0);
    cv::Sobel(height, gy, CV_32F, 0, 1, 3, 1.0 / 8.0);
    const double limit = kSteepSlope * grid.cell;
    steep = (gx.mul(gx) + gy.mul(gy) > limit * limit) & (height > 0.0f);
  }
  cv::Mat label(grid.rows, grid.cols, CV_32S, cv::Scalar(-1));
  const cv::Point steps[4] = {{0, -1}, {0, 1}, {-1, 0}, {1, 0}};
  const auto joins = [&](const cv::Point& q, const cv::Point& n) {
    return occupied(n) && label.at<int>(n.y, n.x) == -1 &&
           std::abs(height.at<float>(n.y, n.x) - height.at<float>(q.y, q.x)) < params.discontinuity;
  };
  int next_id = 0;
  const auto flood = [&](const cv::Point& seed, bool cores_only) {
    std::deque<cv::Point> queue{seed};
    label.at<int>(seed.y, seed.x) = next_id;
    while (!queue.empty()) {
      const cv::Point q = queue.front();
      queue.pop_front();
      for (const cv::Point& step : steps) {
        const cv::Point n = q + step;
        if (!joins(q, n) || (cores_only && steep.at<std::uint8_t>(n.y, n.x))) continue;
        label.at<int>(n.y, n.x) = next_id;
        queue.push_back(n);
      }
    }
    ++next_id;
  };
  for (int r = 0; r < grid.rows; ++r)  // (a)
    for (int c = 0; c < grid.cols; ++c)
      if (occupied({c, r}) && !steep.at<std::uint8_t>(r, c) && label.at<int>(r, c) == -1) flood({c, r}, true);
  {  // (b)
    std::deque<cv::Point> queue;
    for (int r = 0; r < grid.rows; ++r)
      for (int c = 0; c < grid.cols; ++c)
        if (label.at<int>(r, c) >= 0) queue.emplace_back(c, r);
    while (!queue.empty()) {
      const cv::Point q = queue.front();
      queue.pop_front();
      for (const cv::Point& step : steps) {
        const cv::Point n = q + step;
        if (!joins(q, n)) continue;
        label.at<int>(n.y, n.x) = label.at<int>(q.y, q.x);
        queue.push_back(n);
      }
    }
  }
  for (int r = 0; r < grid.rows; ++r)  // (c)
    for (int c = 0; c < grid.cols; ++c)
      if (occupied({c, r}) && label.at<int>(r, c) == -1) flood({c, r}, false);
  std::vector<int> parent(static_cast<size_t>(next_id));  // (d)
  for (int i = 0; i < next_id; ++i) parent[static_cast<size_t>(i)] = i;
  const std::function<int(int)> root = [&](int i) {
    while (parent[static_cast<size_t>(i)] != i) i = parent[static_cast<size_t>(i)] = parent[static_cast<size_t>(parent[static_cast<size_t>(i)])];
    return i;
  };
  {
    std::map<std::pair<int, int>, std::vector<float>> across;
    for (int r = 0; r < grid.rows; ++r)
      for (int c = 0; c < grid.cols; ++c) {
        const int a = label.at<int>(r, c);
        if (a < 0) continue;
        for (const cv::Point& step : {cv::Point(1, 0), cv::Point(0, 1)}) {
          const cv::Point q(c, r), n = q + step;
          if (!occupied(n)) continue;
          const int b = label.at<int>(n.y, n.x);
          if (b < 0 || b == a) continue;
          cv::Point qa = q, nb = n;
          for (int k = 1; k <= kEdgeRadius; ++k) {
            if (occupied(q - k * step) && label.at<int>((q - k * step).y, (q - k * step).x) == a) qa = q - k * step;
            if (occupied(n + k * step) && label.at<int>((n + k * step).y, (n + k * step).x) == b) nb = n + k * step;
          }
          across[{std::min(a, b), std::max(a, b)}].push_back(
              std::abs(height.at<float>(nb.y, nb.x) - height.at<float>(qa.y, qa.x)));
        }
      }
    for (auto& [pair, jumps] : across) {
      std::nth_element(jumps.begin(), jumps.begin() + jumps.size() / 2, jumps.end());
      if (jumps[jumps.size() / 2] < params.discontinuity) parent[static_cast<size_t>(root(pair.second))] = root(pair.first);
    }
  }
  // (e) A component smaller than min_object_area that touches others is a
  // fragment of one of them (a bottle's neck above a stereo-smeared shoulder,
  // a piece of a broken rim, a sliver of a seen side): it joins the neighbour
  // it shares the most boundary with instead of being dropped.
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<long> size(static_cast<size_t>(next_id), 0);
    for (int r = 0; r < grid.rows; ++r)
      for (int c = 0; c < grid.cols; ++c)
        if (label.at<int>(r, c) >= 0) ++size[static_cast<size_t>(root(label.at<int>(r, c)))];
    std::map<std::pair<int, int>, std::vector<float>> contacts;  // height of first minus second
    for (int r = 0; r < grid.rows; ++r)
      for (int c = 0; c < grid.cols; ++c) {
        if (label.at<int>(r, c) < 0) continue;
        const int a = root(label.at<int>(r, c));
        for (const cv::Point& n : {cv::Point(c + 1, r), cv::Point(c, r + 1)}) {
          if (!occupied(n) || label.at<int>(n.y, n.x) < 0) continue;
          const int b = root(label.at<int>(n.y, n.x));
          if (a == b) continue;
          const float dh = height.at<float>(r, c) - height.at<float>(n.y, n.x);
          contacts[{a, b}].push_back(dh);
          contacts[{b, a}].push_back(-dh);
        }
      }
    const double min_cells = params.min_object_area / (grid.cell * grid.cell);
    for (int a = 0; a < next_id; ++a) {
      if (root(a) != a || size[static_cast<size_t>(a)] == 0 ||
          static_cast<double>(size[static_cast<size_t>(a)]) >= min_cells)
        continue;
      int best = -1;
      size_t best_contacts = 0;
      for (auto it = contacts.lower_bound({a, 0}); it != contacts.end() && it->first.first == a; ++it) {
        std::vector<float>& dh = it->second;
        std::nth_element(dh.begin(), dh.begin() + dh.size() / 2, dh.end());
        if (dh[dh.size() / 2] > -params.discontinuity && dh.size() > best_contacts) {
          best = it->first.second;
          best_contacts = dh.size();
        }
      }
      if (best < 0) continue;
      parent[static_cast<size_t>(a)] = root(best);
      changed = true;  // recount: merged fragments may still be small
    }
  }
  std::vector<std::vector<cv::Point>> components;
  {
    std::vector<int> component_of(static_cast<size_t>(next_id), -1);
    for (int r = 0; r < grid.rows; ++r)
      for (int c = 0; c < grid.cols; ++c) {
        const int l = label.at<int>(r, c);
        if (l < 0) continue;
        int& index = component_of[static_cast<size_t>(root(l))];
        if (index < 0) {
          index = static_cast<int>(components.size());
          components.emplace_back();
        }
        components[static_cast<size_t>(index)].emplace_back(c, r);
      }
  }

  // (5)+(6) Layers, polygons, extrusions per object.
  std::vector<int> cell_object(static_cast<size_t>(grid.rows) * grid.cols, -1);
  const double cell_area = grid.cell * grid.cell;
  const size_t min_polygon_cells = static_cast<size_t>(std::ceil(
      std::max(kMinPolygonCells, kMinPolygonObjectFraction * params.min_object_area / cell_area)));
  const double merge_tol = params.layer_merge_tolerance;
  const cv::Mat close_kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3));
  const cv::Mat ring_kernel =
      cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * kBaseRingCells + 1, 2 * kBaseRingCells + 1));
  for (size_t id = 0; id < components.size(); ++id) {
    const auto& cells = components[id];
    if (static_cast<double>(cells.size()) * cell_area < params.min_object_area) continue;
    const cv::Rect box = cv::boundingRect(cells);
    cv::Mat mask = cv::Mat::zeros(grid.rows, grid.cols, CV_8U);
    std::vector<double> heights;
    heights.reserve(cells.size());
    int point_count = 0;
    for (const auto& q : cells) {
      mask.at<std::uint8_t>(q.y, q.x) = 1;
      heights.push_back(height.at<float>(q.y, q.x));
      point_count += count.at<int>(q.y, q.x);
    }
    const cv::Mat foreign = (height > 0.0f) & (mask == 0);

    // Base: the lowest height in a ring around the object (0 = platform).
    cv::Rect ring_box(box.x - kBaseRingCells, box.y - kBaseRingCells, box.width + 2 * kBaseRingCells,
                      box.height + 2 * kBaseRingCells);
    ring_box &= cv::Rect(0, 0, grid.cols, grid.rows);
    cv::Mat grown;
    cv::dilate(mask(ring_box), grown, ring_kernel, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT,
               cv::Scalar(0));
    double base = std::numeric_limits<double>::infinity();
    for (int r = 0; r < ring_box.height; ++r)
      for (int c = 0; c < ring_box.width; ++c)
        if (grown.at<std::uint8_t>(r, c) && !mask(ring_box).at<std::uint8_t>(r, c))
          base = std::min(base, static_cast<double>(height(ring_box).at<float>(r, c)));
    const double lowest = *std::min_element(heights.begin(), heights.end());
    if (!std::isfinite(base) || base >= lowest) base = 0.0;

    std::vector<double> sorted = heights;
    std::sort(sorted.begin(), sorted.end(), std::greater<double>());
    // Layers start at the highest surface that can hold a polygon (the
    // min_polygon_cells-th highest cell): a bottle's neck (7 % of its cells)
    // is kept, fewer stray cells cannot start a layer. (A 90 % quantile lost
    // the neck; a strip of edge artefacts a few mm above a top joins the top's
    // layer, whose z_top is its median.)
    const double top = sorted[std::min(sorted.size(), min_polygon_cells) - 1];

    ModelObject object;
    object.point_count = point_count;
    std::vector<Polygon2> run_ref;
    double run_top = 0.0, run_bottom = 0.0;
    bool first_run = true;
    const auto emit_run = [&]() {
      for (const auto& polygon : run_ref) object.extrusions.push_back({polygon, run_bottom, run_top});
      first_run = false;
    };
    cv::Mat region(grid.rows, grid.cols, CV_8U);
    for (int k = 0; top - k * params.layer_height > base; ++k) {
      const double band_top = top - k * params.layer_height;
      const double band_bottom = std::max(base, band_top - params.layer_height);
      const double level = band_top - kLevelFraction * (band_top - band_bottom);
      region.setTo(0);
      std::vector<double> region_heights;
      // A measured cell belongs to the layer if one of its central points
      // reaches the level; a filled cell if its filled height does.
      for (const auto& q : cells) {
        const float h = height.at<float>(q.y, q.x);
        bool in = false;
        if (filled.at<std::uint8_t>(q.y, q.x)) {
          in = h >= level;
        } else {
          const size_t cell = static_cast<size_t>(q.y) * grid.cols + q.x;
          for (int i = cell_start[cell]; i < cell_start[cell + 1] && !in; ++i)
            in = central_heights[i] >= level;
        }
        if (in) {
          region.at<std::uint8_t>(q.y, q.x) = 1;
          region_heights.push_back(h);
        }
      }
      // Fill the holes and notches sparse sampling leaves in the region.
      {
        // One cell of padding with a zero border: the closing must not grow
        // the region to its crop's edge.
        const cv::Rect padded = cv::Rect(box.x - 1, box.y - 1, box.width + 2, box.height + 2) &
                                cv::Rect(0, 0, grid.cols, grid.rows);
        cv::Mat closed;
        cv::morphologyEx(region(padded).clone(), closed, cv::MORPH_CLOSE, close_kernel, cv::Point(-1, -1),
                         1, cv::BORDER_CONSTANT, cv::Scalar(0));
        cv::Mat roi = region(padded);
        cv::bitwise_and(closed, mask(padded), roi);
      }
      std::vector<Polygon2> polygons = layer_polygons(region, foreign, box, grid, params);
      if (polygons.empty()) continue;
      if (!run_ref.empty() && same_polygons(polygons, run_ref, merge_tol)) {
        run_bottom = band_bottom;
        continue;
      }
      if (!run_ref.empty()) emit_run();
      run_top = band_top;
      if (first_run) {
        // The top extrusion ends at the measured surface, not the band top
        // (which may lie above it when an outlier patch set the top).
        std::nth_element(region_heights.begin(), region_heights.begin() + region_heights.size() / 2,
                         region_heights.end());
        run_top = region_heights[region_heights.size() / 2];
      }
      run_bottom = band_bottom;
      run_ref = std::move(polygons);
    }
    if (!run_ref.empty()) {
      run_bottom = base;
      emit_run();
    }
    if (object.extrusions.empty()) continue;

    double volume = 0.0;
    Eigen::Vector3d moment = Eigen::Vector3d::Zero();
    for (const auto& e : object.extrusions) {
      const double v = signed_area(e.polygon) * (e.z_top - e.z_bottom);
      const Eigen::Vector2d c = polygon_centroid(e.polygon);
      moment += v * Eigen::Vector3d(c.x(), c.y(), 0.5 * (e.z_top + e.z_bottom));
      volume += v;
      object.z_top = std::max(object.z_top, e.z_top);
    }
    object.centroid_W = volume > 0.0 ? Eigen::Vector3d(moment / volume) : Eigen::Vector3d::Zero();
    object.id = static_cast<int>(model.objects.size());
    for (const auto& q : cells) cell_object[static_cast<size_t>(q.y) * grid.cols + q.x] = object.id;
    model.objects.push_back(std::move(object));
  }
  // A point in a cell of no object (a seen side's cells just outside the
  // footprint form slivers that are dropped) goes to an object of a
  // neighbouring cell, the first in row-major order.
  for (size_t i = 0; i < point_cell.size(); ++i) {
    const int cell = point_cell[i];
    int object = cell_object[static_cast<size_t>(cell)];
    const int r = cell / grid.cols, c = cell % grid.cols;
    for (int nr = std::max(0, r - 1); object < 0 && nr <= std::min(grid.rows - 1, r + 1); ++nr)
      for (int nc = std::max(0, c - 1); object < 0 && nc <= std::min(grid.cols - 1, c + 1); ++nc)
        object = cell_object[static_cast<size_t>(nr) * grid.cols + nc];
    model.point_object[static_cast<size_t>(point_index[i])] = object;
  }
  return model;
}

}  // namespace graspcell

namespace graspcell {

int surface_count(const ModelObject& object) {
  int surfaces = 0;
  for (const Extrusion& e : object.extrusions) surfaces += static_cast<int>(e.polygon.size()) + 2;
  return surfaces;
}

}  // namespace graspcell

namespace graspcell {

cv::Mat project_model_labels(const SurfaceModel& model, const CameraRig& rig) {
  cv::Mat labels(rig.height, rig.width, CV_32S, cv::Scalar(-1));
  const Eigen::Isometry3d X_LW = rig.X_WL.inverse();
  struct Item {
    double distance;
    int object;
    const Extrusion* extrusion;
  };
  std::vector<Item> items;
  for (const ModelObject& o : model.objects)
    for (const Extrusion& e : o.extrusions) {
      const Eigen::Vector2d c = polygon_centroid(e.polygon);
      items.push_back({(X_LW * Eigen::Vector3d(c.x(), c.y(), e.z_top)).norm(), o.id, &e});
    }
  std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) { return a.distance > b.distance; });
  // Sub-pixel vertex positions (8 fractional bits) for cv::fillPoly.
  constexpr int kShift = 8;
  const auto project = [&](const Eigen::Vector2d& xy, double z, cv::Point* out) {
    const Eigen::Vector3d p_L = X_LW * Eigen::Vector3d(xy.x(), xy.y(), z);
    if (p_L.z() <= 1e-6) return false;
    const double u = rig.fx * p_L.x() / p_L.z() + rig.cx, v = rig.fy * p_L.y() / p_L.z() + rig.cy;
    *out = cv::Point(static_cast<int>(std::lround(u * (1 << kShift))), static_cast<int>(std::lround(v * (1 << kShift))));
    return true;
  };
  for (const Item& item : items) {
    const Polygon2& polygon = item.extrusion->polygon;
    const size_t n = polygon.size();
    std::vector<cv::Point> top(n), bottom(n);
    bool visible = true;
    for (size_t i = 0; i < n && visible; ++i)
      visible = project(polygon[i], item.extrusion->z_top, &top[i]) &&
                project(polygon[i], item.extrusion->z_bottom, &bottom[i]);
    if (!visible) continue;
    std::vector<std::vector<cv::Point>> faces{top, bottom};
    for (size_t i = 0; i < n; ++i) faces.push_back({top[i], top[(i + 1) % n], bottom[(i + 1) % n], bottom[i]});
    for (const auto& face : faces)
      cv::fillPoly(labels, std::vector<std::vector<cv::Point>>{face}, cv::Scalar(item.object), cv::LINE_8, kShift);
  }
  return labels;
}

}  // namespace graspcell
