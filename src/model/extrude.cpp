/// Steps 5 and 6 of build_model: layers, contour polygons (bores kept open, edges offset) and extrusions of one object.
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include <Eigen/Eigenvalues>
#include <opencv2/imgproc.hpp>

#include "model/model_internal.hpp"

namespace graspcell::model_detail {
namespace {

/// A cell is in a layer if its surface reaches this fraction of the band
/// below the band's top (1 = the band bottom): low enough that measurement
/// noise of a flat top (about 1 mm) keeps every cell of it in the top layer.
constexpr double kLevelFraction = 0.75;
/// Layer polygons smaller than this many cells, or than this fraction of
/// params.min_object_area, are dropped (raster debris, stereo outlier patches).
constexpr double kMinPolygonCells = 4.0;
constexpr double kMinPolygonObjectFraction = 0.25;
/// ModelObject::z_peak is the height of the object's kPeakCells-th highest cell.
constexpr std::size_t kPeakCells = 4;
/// Outward shift (cells) of a polygon edge from the centres of its boundary
/// cells. A boundary cell is in when a point of its central square
/// (kCentreFraction, segment.cpp) is on the surface: with dense points its centre would lie
/// 0.15 cell inside the edge on average, with the 1.2 mm point spacing of a
/// 0.7 m view (about one point per central square) further in. Half a cell
/// (the cells' squares) grew every footprint by ~0.5 px in the image, a few
/// percent of IoU on the 30 px objects of generated scenes; 0.3 keeps the
/// synthetic boxes' areas within 5 % (0.25 does not: they shrink).
constexpr double kEdgeOffset = 0.3;
/// Ring (cells) around an object searched for the surface it rests on.
constexpr int kBaseRingCells = 2;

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

/// A directed line through `point` along unit `dir` (world xy, m).
struct Line {
  Eigen::Vector2d point;
  Eigen::Vector2d dir;
  Eigen::Vector2d start;  ///< the simplified edge's first corner (m)
  double length = 0.0;    ///< of the simplified edge it came from (m)
  std::vector<Eigen::Vector2d> cells;  ///< the contour cell centres it was fitted to (m)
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
  return {mean, dir, from, chord.norm(), points};
}

/// Least-squares line through the cells of `a` and `b` (consecutive lines)
/// and the corner between them, from a's first corner to `to`.
Line merge_lines(const Line& a, const Line& b, const Eigen::Vector2d& to) {
  std::vector<Eigen::Vector2d> cells = a.cells;
  cells.push_back(b.start);
  cells.insert(cells.end(), b.cells.begin(), b.cells.end());
  return fit_line(cells, a.start, to);
}

/// Merges consecutive lines of `lines` (a closed chain, each from its
/// `start` to the next one's) into one refitted line, the best-fitting pair
/// first, while more than three remain and a pair is straight within
/// `tolerance` (m): the merged line passes within `tolerance` of both lines'
/// cells and the corner between them, and the two lines turn by no more than
/// moving the shorter one's ends by `tolerance` could (atan(2 tolerance / its
/// length)). approxPolyDP measures a corner against the chord between its
/// neighbours, themselves raster cells: the boundary cells of a straight edge
/// spread over about a cell across it, and a boundary cell whose central
/// square caught no point (more of them once the colour step has removed the
/// fattening) adds a cell, so a one-cell tolerance splits straight edges, and
/// a short piece's refitted line turns by 10-15 degrees. The turn limit keeps
/// short real edges: a thin wall's 2-cell end turns by about 90 degrees.
void merge_straight_lines(double tolerance, std::vector<Line>* lines_out) {
  std::vector<Line>& lines = *lines_out;
  while (lines.size() > 3) {
    const size_t n = lines.size();
    size_t best = n;
    double best_residual = tolerance;
    Line best_line;
    for (size_t k = 0; k < n; ++k) {
      const Line& a = lines[(k + n - 1) % n];
      const Line& b = lines[k];
      const double turn = std::acos(std::clamp(a.dir.dot(b.dir), -1.0, 1.0));
      if (turn > std::atan2(2.0 * tolerance, std::min(a.length, b.length))) continue;
      Line merged = merge_lines(a, b, lines[(k + 1) % n].start);
      double residual = 0.0;
      for (const auto& p : merged.cells) residual = std::max(residual, std::abs(cross2(merged.dir, p - merged.point)));
      if (residual > best_residual || (residual == best_residual && best < n)) continue;
      best = k;
      best_residual = residual;
      best_line = std::move(merged);
    }
    if (best == n) return;
    lines[(best + n - 1) % n] = std::move(best_line);
    lines.erase(lines.begin() + static_cast<long>(best));
  }
}

/// The contour indices of approxPolyDP's corners `approx` (a cyclic
/// subsequence of `contour`), in order; empty if they cannot be recovered.
std::vector<size_t> corner_indices(const std::vector<cv::Point>& contour, const std::vector<cv::Point>& approx) {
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
  return index;
}

/// One line per simplified edge (corner k to corner k+1, contour indices
/// `index`), fitted by least squares to the contour cells it spans; ordered
/// CCW in world xy.
std::vector<Line> edge_lines(const std::vector<cv::Point>& contour, const std::vector<cv::Point>& approx,
                             const std::vector<size_t>& index, const Grid& grid) {
  const size_t m = contour.size();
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
  return lines;
}

/// Drops edges shorter than `short_edge` (m) flanked by edges at least
/// twice as long when the long ones meet within `short_edge` of it (a corner
/// clipped by the raster), while more than three edges remain.
void drop_clipped_corners(double short_edge, std::vector<Line>* lines_io) {
  std::vector<Line>& lines = *lines_io;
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
}

/// The vertices where consecutive edges intersect; where they are nearly
/// parallel or meet farther than `short_edge` (m) from the edge's start, the
/// corner itself, moved outward by kEdgeOffset cells.
Polygon2 edge_intersections(const std::vector<Line>& lines, double short_edge, const Grid& grid) {
  Polygon2 polygon;
  for (size_t k = 0; k < lines.size(); ++k) {
    const Line& prev = lines[(k + lines.size() - 1) % lines.size()];
    Eigen::Vector2d p;
    const Eigen::Vector2d outward = Eigen::Vector2d(prev.dir.y() + lines[k].dir.y(),
                                                    -prev.dir.x() - lines[k].dir.x());
    const Eigen::Vector2d fallback =
        lines[k].start + kEdgeOffset * grid.cell * (outward.norm() > 1e-9 ? Eigen::Vector2d(outward.normalized())
                                                                  : Eigen::Vector2d::Zero());
    if (!intersect(prev, lines[k], &p) || (p - lines[k].start).norm() > short_edge) p = fallback;
    polygon.push_back(p);
  }
  return polygon;
}

/// Drops vertices within `tolerance` (m) of their neighbours' chord (small
/// steps left by the raster), the closest first, while more than three remain.
void drop_raster_steps(double tolerance, Polygon2* polygon_io) {
  Polygon2& polygon = *polygon_io;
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
    if (smallest >= tolerance) break;
    polygon.erase(polygon.begin() + static_cast<long>(worst));
  }
}

/// Polygon of one contour: approxPolyDP picks the corners, each simplified
/// edge is refitted by least squares to the contour cells it spans,
/// consecutive edges that are straight within polygon_tolerance are merged
/// (merge_straight_lines), the edges are moved outward by kEdgeOffset cells
/// (contour points are boundary cell centres), and consecutive edges
/// intersect in the vertices. A short edge between two long
/// ones (a corner clipped by the raster) is replaced by the long edges'
/// intersection. World xy, CCW.
Polygon2 contour_polygon(const std::vector<cv::Point>& contour, const Grid& grid,
                         const ModelParams& params) {
  std::vector<cv::Point> approx;
  cv::approxPolyDP(contour, approx, params.polygon_tolerance / grid.cell, true);
  if (approx.size() < 3) return {};
  const std::vector<size_t> index = corner_indices(contour, approx);
  if (index.empty()) return {};
  std::vector<Line> lines = edge_lines(contour, approx, index, grid);
  merge_straight_lines(params.polygon_tolerance, &lines);
  // For CCW, the outward normal of direction t is (t.y, -t.x).
  for (auto& l : lines) l.point += kEdgeOffset * grid.cell * Eigen::Vector2d(l.dir.y(), -l.dir.x());
  const double short_edge = 2.0 * (params.polygon_tolerance + grid.cell);
  drop_clipped_corners(short_edge, &lines);
  Polygon2 polygon = edge_intersections(lines, short_edge, grid);
  drop_raster_steps(params.polygon_tolerance, &polygon);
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

/// Base (m above the platform) of the object whose cells are set in `mask`
/// (CV_8U, grid-sized) within `box`, with the lowest cell height `lowest`:
/// the lowest height in a kBaseRingCells ring around it (the object it rests
/// on), or 0 (the platform) if the ring holds none below `lowest`.
double object_base(const cv::Mat& mask, const cv::Rect& box, double lowest, const HeightMap& map) {
  const Grid& grid = map.grid;
  const cv::Mat& height = map.height;
  const cv::Mat ring_kernel =
      cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * kBaseRingCells + 1, 2 * kBaseRingCells + 1));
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
  if (!std::isfinite(base) || base >= lowest) base = 0.0;
  return base;
}

/// The layer at `level` (m) of the object `cells` (col, row; set in `mask`,
/// CV_8U grid-sized, within `box`): sets in `region` (CV_8U, grid-sized) a
/// measured cell with a central point reaching `level` and a filled cell
/// whose height does, closed 3x3 within `mask`; appends the heights (m) of
/// the cells set before the closing to `region_heights`.
void layer_region(const std::vector<cv::Point>& cells, const HeightMap& map, const cv::Mat& mask,
                  const cv::Rect& box, double level, cv::Mat* region_out, std::vector<double>* region_heights) {
  const Grid& grid = map.grid;
  cv::Mat& region = *region_out;
  region.setTo(0);
  // A measured cell belongs to the layer if one of its central points
  // reaches the level; a filled cell if its filled height does.
  for (const auto& q : cells) {
    const float h = map.height.at<float>(q.y, q.x);
    bool in = false;
    if (map.filled.at<std::uint8_t>(q.y, q.x)) {
      in = h >= level;
    } else {
      const size_t cell = static_cast<size_t>(q.y) * grid.cols + q.x;
      for (int i = map.cell_start[cell]; i < map.cell_start[cell + 1] && !in; ++i)
        in = map.central_heights[i] >= level;
    }
    if (in) {
      region.at<std::uint8_t>(q.y, q.x) = 1;
      region_heights->push_back(h);
    }
  }
  // Fill the holes and notches sparse sampling leaves in the region. One cell
  // of padding with a zero border: the closing must not grow the region to
  // its crop's edge.
  const cv::Mat close_kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3));
  const cv::Rect padded = cv::Rect(box.x - 1, box.y - 1, box.width + 2, box.height + 2) &
                          cv::Rect(0, 0, grid.cols, grid.rows);
  cv::Mat closed;
  cv::morphologyEx(region(padded).clone(), closed, cv::MORPH_CLOSE, close_kernel, cv::Point(-1, -1),
                   1, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::Mat roi = region(padded);
  cv::bitwise_and(closed, mask(padded), roi);
}

/// Sets object->centroid_W (the extrusions' volume centroid, m) and
/// object->z_top (the highest extrusion top, m).
void set_centroid_and_top(ModelObject* object) {
  double volume = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (const auto& e : object->extrusions) {
    const double v = signed_area(e.polygon) * (e.z_top - e.z_bottom);
    const Eigen::Vector2d c = polygon_centroid(e.polygon);
    moment += v * Eigen::Vector3d(c.x(), c.y(), 0.5 * (e.z_top + e.z_bottom));
    volume += v;
    object->z_top = std::max(object->z_top, e.z_top);
  }
  object->centroid_W = volume > 0.0 ? Eigen::Vector3d(moment / volume) : Eigen::Vector3d::Zero();
}

}  // namespace

ModelObject extrude_object(const std::vector<cv::Point>& cells, const HeightMap& map, const ModelParams& params) {
  const Grid& grid = map.grid;
  const cv::Mat& height = map.height;
  ModelObject object;
  const double cell_area = grid.cell * grid.cell;
  if (static_cast<double>(cells.size()) * cell_area < params.min_object_area) return object;
  const size_t min_polygon_cells = static_cast<size_t>(std::ceil(
      std::max(kMinPolygonCells, kMinPolygonObjectFraction * params.min_object_area / cell_area)));
  const double merge_tol = params.layer_merge_tolerance;
  const cv::Rect box = cv::boundingRect(cells);
  cv::Mat mask = cv::Mat::zeros(grid.rows, grid.cols, CV_8U);
  std::vector<double> heights;
  heights.reserve(cells.size());
  int point_count = 0;
  for (const auto& q : cells) {
    mask.at<std::uint8_t>(q.y, q.x) = 1;
    heights.push_back(height.at<float>(q.y, q.x));
    point_count += map.count.at<int>(q.y, q.x);
  }
  const cv::Mat foreign = (height > 0.0f) & (mask == 0);
  const double base = object_base(mask, box, *std::min_element(heights.begin(), heights.end()), map);

  std::vector<double> sorted = heights;
  std::sort(sorted.begin(), sorted.end(), std::greater<double>());
  // Layers start at the highest surface that can hold a polygon (the
  // min_polygon_cells-th highest cell): a bottle's neck (7 % of its cells)
  // is kept, fewer stray cells cannot start a layer. (A 90 % quantile lost
  // the neck; a strip of edge artefacts a few mm above a top joins the top's
  // layer, whose z_top is its median.)
  const double top = sorted[std::min(sorted.size(), min_polygon_cells) - 1];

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
    std::vector<double> region_heights;
    layer_region(cells, map, mask, box, level, &region, &region_heights);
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
  if (!object.extrusions.empty()) {
    set_centroid_and_top(&object);
    object.z_peak = std::max(object.z_top, sorted[std::min(sorted.size(), kPeakCells) - 1]);
  }
  return object;
}

}  // namespace graspcell::model_detail
