/// Steps 2 to 4 of build_model: the height map (top-cluster cell heights) and its segmentation at depth discontinuities.
#include <algorithm>
#include <cmath>
#include <map>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "model/model_internal.hpp"

namespace graspcell::model_detail {
namespace {

/// A point speaks for its cell's layer membership only if it lies within this
/// fraction of a cell (Chebyshev) of the cell centre: a cell is then in a
/// layer about when its centre is on the surface, and the points of a side
/// face lying on a cell boundary do not claim the cell beyond it.
constexpr double kCentreFraction = 0.35;
/// Cells beyond a boundary between two segments, on either side, whose
/// heights are compared: a stereo edge ramps over about a matching block
/// (5 px, ~3 cells at 0.7 m).
constexpr int kEdgeRadius = 3;
/// Height-map slope (dimensionless, dz per dx; 1 = 45 degrees) above which a
/// cell is a rim or a ramp rather than a surface a segment grows over.
constexpr double kSteepSlope = 1.0;
/// A segment standing above the one segment it touches is a wall of that
/// segment's object (an L bracket's upright arm beside its flat arm) when its
/// footprint's short side (minimum-area rectangle) is under this fraction of
/// the step (dimensionless; the generated brackets' arms, 13-15 mm wide in
/// the height map and 36-67 mm above their base, give 0.23-0.36; a box
/// standing beside or on another one is rarely this slender).
constexpr double kWallSlenderness = 0.5;
/// ... and it touches the lower segment along at least this fraction of its
/// footprint's long side (dimensionless): a wall rises from its base's edge.
constexpr double kWallContact = 0.5;

/// Groups the kept points' heights (m) by cell (counting sort): fills
/// map->cell_start and map->central_heights from map->point_cell and returns
/// all the heights in the same order.
std::vector<float> group_by_cell(const std::vector<float>& point_height, const std::vector<std::uint8_t>& point_central,
                                 HeightMap* map) {
  const Grid& grid = map->grid;
  const std::vector<int>& point_cell = map->point_cell;
  std::vector<int>& cell_start = map->cell_start;
  cell_start.assign(static_cast<size_t>(grid.rows) * grid.cols + 1, 0);
  for (int c : point_cell) ++cell_start[static_cast<size_t>(c) + 1];
  for (size_t i = 1; i < cell_start.size(); ++i) cell_start[i] += cell_start[i - 1];
  std::vector<float> heights_by_cell(point_height.size());
  std::vector<float>& central_heights = map->central_heights;
  central_heights.assign(point_height.size(), -1.0f);  // -1: not central
  {
    std::vector<int> next(cell_start.begin(), cell_start.end() - 1);
    for (size_t i = 0; i < point_cell.size(); ++i) {
      const int slot = next[point_cell[i]]++;
      heights_by_cell[slot] = point_height[i];
      if (point_central[i]) central_heights[slot] = point_height[i];
    }
  }
  return heights_by_cell;
}

/// Sets map->height (m) from `heights` (group_by_cell's order; each cell's
/// run is sorted in place).
void set_top_cluster_heights(std::vector<float>* heights, const ModelParams& params, HeightMap* map) {
  const Grid& grid = map->grid;
  const std::vector<int>& cell_start = map->cell_start;
  std::vector<float>& heights_by_cell = *heights;
  cv::Mat& height = map->height;
  // Cell height: the median of the cell's top cluster, its points within
  // platform_tolerance below the second highest. A cell on a footprint's
  // boundary mixes the top with the seen side face below it (a 60 mm wall
  // seen at 0.25 rad puts a dozen points in one cell beside three of the top):
  // the plain median gave such cells mid-wall heights, which split thin rims
  // (tubes, broken cylinders) into fragments at false discontinuities. The
  // second highest ignores a single stereo outlier; a cell all on one surface
  // keeps about its plain median.
  // Rows side by side: each cell's run and height are its own.
  cv::parallel_for_(cv::Range(0, grid.rows), [&](const cv::Range& rows) {
    for (int r = rows.start; r < rows.end; ++r)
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
  });
}

/// Empties the cells of map->height holding fewer than half `median_count`
/// points, then fills empty cells from a 3x3 grey closing where it reaches
/// params.platform_tolerance (m), marking them in map->filled.
void close_sparse_cells(int median_count, const ModelParams& params, HeightMap* map) {
  const Grid& grid = map->grid;
  const cv::Mat& count = map->count;
  cv::Mat& height = map->height;
  map->filled = cv::Mat::zeros(grid.rows, grid.cols, CV_8U);
  cv::Mat& filled = map->filled;
  for (int r = 0; r < grid.rows; ++r)
    for (int c = 0; c < grid.cols; ++c)
      if (2 * count.at<int>(r, c) < median_count) height.at<float>(r, c) = 0.0f;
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

/// True if cell p (col, row) is inside the grid and has a height.
bool occupied(const HeightMap& map, const cv::Point& p) {
  return p.x >= 0 && p.y >= 0 && p.x < map.grid.cols && p.y < map.grid.rows && map.height.at<float>(p.y, p.x) > 0.0f;
}

/// The segments of the height map: per cell a segment label (CV_32S, -1 =
/// none), and a union-find forest over the labels whose roots are the
/// components.
struct Segments {
  cv::Mat label;
  cv::Rect box;             ///< the occupied cells' bounding box: every label lies inside it
  int count = 0;            ///< labels 0 .. count - 1
  std::vector<int> parent;  ///< union-find parent per label
  /// The root of label i (path halving).
  int root(int i) {
    while (parent[static_cast<size_t>(i)] != i) i = parent[static_cast<size_t>(i)] = parent[static_cast<size_t>(parent[static_cast<size_t>(i)])];
    return i;
  }
};

/// Steps (a) to (c) of segment_components: 4-connected segments of the
/// cells, neighbours joined when their heights differ by less than
/// params.discontinuity (m); each label its own root.
Segments grow_segments(const HeightMap& map, const ModelParams& params) {
  const Grid& grid = map.grid;
  const cv::Mat& height = map.height;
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
    return occupied(map, n) && label.at<int>(n.y, n.x) == -1 &&
           std::abs(height.at<float>(n.y, n.x) - height.at<float>(q.y, q.x)) < params.discontinuity;
  };
  int next_id = 0;
  // Breadth first: a vector with a read index is the FIFO queue.
  std::vector<cv::Point> queue;
  const auto flood = [&](const cv::Point& seed, bool cores_only) {
    queue.assign(1, seed);
    label.at<int>(seed.y, seed.x) = next_id;
    for (size_t head = 0; head < queue.size(); ++head) {
      const cv::Point q = queue[head];
      for (const cv::Point& step : steps) {
        const cv::Point n = q + step;
        if (!joins(q, n) || (cores_only && steep.at<std::uint8_t>(n.y, n.x))) continue;
        label.at<int>(n.y, n.x) = next_id;
        queue.push_back(n);
      }
    }
    ++next_id;
  };
  // No cell outside the occupied cells' box is occupied: the loops over
  // cells run inside it.
  const cv::Rect box = cv::boundingRect(height > 0.0f);
  for (int r = box.y; r < box.y + box.height; ++r)  // (a)
    for (int c = box.x; c < box.x + box.width; ++c)
      if (occupied(map, {c, r}) && !steep.at<std::uint8_t>(r, c) && label.at<int>(r, c) == -1) flood({c, r}, true);
  {  // (b)
    queue.clear();
    for (int r = box.y; r < box.y + box.height; ++r)
      for (int c = box.x; c < box.x + box.width; ++c)
        if (label.at<int>(r, c) >= 0) queue.emplace_back(c, r);
    for (size_t head = 0; head < queue.size(); ++head) {
      const cv::Point q = queue[head];
      for (const cv::Point& step : steps) {
        const cv::Point n = q + step;
        if (!joins(q, n)) continue;
        label.at<int>(n.y, n.x) = label.at<int>(q.y, q.x);
        queue.push_back(n);
      }
    }
  }
  for (int r = box.y; r < box.y + box.height; ++r)  // (c)
    for (int c = box.x; c < box.x + box.width; ++c)
      if (occupied(map, {c, r}) && label.at<int>(r, c) == -1) flood({c, r}, false);
  Segments segments;
  segments.label = label;
  segments.box = box;
  segments.count = next_id;
  segments.parent.resize(static_cast<size_t>(next_id));
  for (int i = 0; i < next_id; ++i) segments.parent[static_cast<size_t>(i)] = i;
  return segments;
}

/// Per pair of touching groups (first < second; `group` maps a segment label
/// to its group): the height differences (m, second minus first) across
/// their shared boundary, each between the cells kEdgeRadius beyond it on
/// either side (or the farthest of the group's cells before that); one per
/// boundary cell edge, so the count is the boundary's length in cells.
template <typename Group>
std::map<std::pair<int, int>, std::vector<float>> jumps_across(const HeightMap& map, const cv::Mat& label,
                                                               const cv::Rect& box, const Group& group) {
  const cv::Mat& height = map.height;
  const auto group_at = [&](const cv::Point& p) {
    return occupied(map, p) && label.at<int>(p.y, p.x) >= 0 ? group(label.at<int>(p.y, p.x)) : -1;
  };
  std::map<std::pair<int, int>, std::vector<float>> across;
  for (int r = box.y; r < box.y + box.height; ++r)
    for (int c = box.x; c < box.x + box.width; ++c) {
      if (label.at<int>(r, c) < 0) continue;
      const int a = group(label.at<int>(r, c));
      for (const cv::Point& step : {cv::Point(1, 0), cv::Point(0, 1)}) {
        const cv::Point q(c, r), n = q + step;
        if (!occupied(map, n) || label.at<int>(n.y, n.x) < 0) continue;
        const int b = group_at(n);
        if (b == a) continue;
        cv::Point qa = q, nb = n;
        for (int k = 1; k <= kEdgeRadius; ++k) {
          if (group_at(q - k * step) == a) qa = q - k * step;
          if (group_at(n + k * step) == b) nb = n + k * step;
        }
        const float dh = height.at<float>(nb.y, nb.x) - height.at<float>(qa.y, qa.x);
        if (a < b)
          across[{a, b}].push_back(dh);
        else
          across[{b, a}].push_back(-dh);
      }
    }
  return across;
}

/// The median of `values` (reordered), which must not be empty.
float median(std::vector<float>* values) {
  std::nth_element(values->begin(), values->begin() + values->size() / 2, values->end());
  return (*values)[values->size() / 2];
}

/// Step (d) of segment_components: merges touching segments whose heights
/// kEdgeRadius cells either side of their shared boundary differ by less
/// than params.discontinuity (m), the median over the boundary.
void merge_across_edges(const HeightMap& map, const ModelParams& params, Segments* segments) {
  std::vector<int>& parent = segments->parent;
  const auto root = [&](int i) { return segments->root(i); };
  for (auto& [pair, jumps] : jumps_across(map, segments->label, segments->box, [](int l) { return l; })) {
    for (float& jump : jumps) jump = std::abs(jump);
    if (median(&jumps) < params.discontinuity) parent[static_cast<size_t>(root(pair.second))] = root(pair.first);
  }
}

/// Step (e) of segment_components: a segment smaller than
/// params.min_object_area (m^2) that touches others is a fragment of one of
/// them (a bottle's neck above a stereo-smeared shoulder, a piece of a broken
/// rim, a sliver of a seen side): it joins the neighbour it shares the most
/// boundary with, unless it lies lower by params.discontinuity (m), instead of
/// being dropped.
void merge_fragments(const HeightMap& map, const ModelParams& params, Segments* segments) {
  const Grid& grid = map.grid;
  const cv::Mat& height = map.height;
  const cv::Mat& label = segments->label;
  const cv::Rect& box = segments->box;
  std::vector<int>& parent = segments->parent;
  const int next_id = segments->count;
  const auto root = [&](int i) { return segments->root(i); };
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<long> size(static_cast<size_t>(next_id), 0);
    for (int r = box.y; r < box.y + box.height; ++r)
      for (int c = box.x; c < box.x + box.width; ++c)
        if (label.at<int>(r, c) >= 0) ++size[static_cast<size_t>(root(label.at<int>(r, c)))];
    std::map<std::pair<int, int>, std::vector<float>> contacts;  // height of first minus second
    for (int r = box.y; r < box.y + box.height; ++r)
      for (int c = box.x; c < box.x + box.width; ++c) {
        if (label.at<int>(r, c) < 0) continue;
        const int a = root(label.at<int>(r, c));
        for (const cv::Point& n : {cv::Point(c + 1, r), cv::Point(c, r + 1)}) {
          if (!occupied(map, n) || label.at<int>(n.y, n.x) < 0) continue;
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
}

/// Step (f) of segment_components: a segment whose only neighbour of at
/// least params.min_object_area (m^2) lies lower by params.discontinuity (m)
/// or more (median across the boundary, kEdgeRadius cells out), is smaller
/// than that neighbour and is a slender wall along its edge
/// (kWallSlenderness, kWallContact) is the upright part of the neighbour's
/// object and joins it.
void merge_walls(const HeightMap& map, const ModelParams& params, Segments* segments) {
  const double cell = map.grid.cell;
  const cv::Mat& label = segments->label;
  const auto root = [&](int i) { return segments->root(i); };
  std::vector<std::vector<cv::Point>> cells(static_cast<size_t>(segments->count));
  const cv::Rect& box = segments->box;
  for (int r = box.y; r < box.y + box.height; ++r)
    for (int c = box.x; c < box.x + box.width; ++c)
      if (label.at<int>(r, c) >= 0) cells[static_cast<size_t>(root(label.at<int>(r, c)))].emplace_back(c, r);
  auto across = jumps_across(map, label, box, root);
  // Neighbours smaller than params.min_object_area (slivers of seen sides
  // and fringes, which extrude_object drops) do not count.
  const double min_cells = params.min_object_area / (cell * cell);
  const auto counts = [&](int s) { return static_cast<double>(cells[static_cast<size_t>(s)].size()) >= min_cells; };
  std::vector<int> neighbours(static_cast<size_t>(segments->count), 0);
  for (const auto& [pair, jumps] : across) {
    if (counts(pair.second)) ++neighbours[static_cast<size_t>(pair.first)];
    if (counts(pair.first)) ++neighbours[static_cast<size_t>(pair.second)];
  }
  std::vector<std::pair<int, int>> joins;  // (wall, base)
  for (auto& [pair, jumps] : across) {
    const size_t contact = jumps.size();
    const float jump = median(&jumps);
    const int upper = jump > 0.0f ? pair.second : pair.first, lower = jump > 0.0f ? pair.first : pair.second;
    const double step = std::abs(jump);
    const std::vector<cv::Point>& wall = cells[static_cast<size_t>(upper)];
    if (step < params.discontinuity || !counts(lower) || neighbours[static_cast<size_t>(upper)] != 1 ||
        wall.size() >= cells[static_cast<size_t>(lower)].size())
      continue;
    const cv::Size2f extent = cv::minAreaRect(wall).size;
    const double short_side = (std::min(extent.width, extent.height) + 1.0) * cell;
    const double long_side = (std::max(extent.width, extent.height) + 1.0) * cell;
    if (short_side < kWallSlenderness * step && static_cast<double>(contact) * cell >= kWallContact * long_side)
      joins.emplace_back(upper, lower);
  }
  for (const auto& [wall, base] : joins) segments->parent[static_cast<size_t>(root(wall))] = root(base);
}

}  // namespace

KeptPoints keep_points(const PointCloudView& cloud, const Plane& plane, const std::vector<ObstacleSpec>& obstacles,
                       const Workspace& workspace, const ModelParams& params) {
  KeptPoints kept;
  Grid& grid = kept.grid;
  grid.cell = params.cell_size;
  grid.x0 = -workspace.half_x;
  grid.y0 = -workspace.half_y;
  grid.cols = std::max(1, static_cast<int>(std::ceil(2.0 * workspace.half_x / grid.cell)));
  grid.rows = std::max(1, static_cast<int>(std::ceil(2.0 * workspace.half_y / grid.cell)));
  // Stripes of the cloud filtered side by side, then joined in cloud order.
  constexpr int kStripes = 8;
  const size_t n = cloud.points_W.size();
  std::vector<KeptPoints> stripe(kStripes);
  cv::parallel_for_(cv::Range(0, kStripes), [&](const cv::Range& range) {
    for (int s = range.start; s < range.end; ++s) {
      // Filled in a local, then moved: the stripes' vector headers share cache lines.
      KeptPoints out;
      const size_t begin = n * static_cast<size_t>(s) / kStripes, end = n * static_cast<size_t>(s + 1) / kStripes;
      for (size_t index = begin; index < end; ++index) {
        const Eigen::Vector3d p = cloud.points_W[index].cast<double>();
        if (!p.allFinite() || !workspace.contains(p)) continue;
        const double h = plane.height(p);
        if (h < params.platform_tolerance) continue;
        if (inside_any_obstacle(obstacles, p, params.platform_tolerance)) continue;
        const double fx = (p.x() - grid.x0) / grid.cell, fy = (p.y() - grid.y0) / grid.cell;
        const int col = std::clamp(static_cast<int>(fx), 0, grid.cols - 1);
        const int row = std::clamp(static_cast<int>(fy), 0, grid.rows - 1);
        out.push_back(static_cast<int>(index), row * grid.cols + col, static_cast<float>(h),
                      std::max(std::abs(fx - col - 0.5), std::abs(fy - row - 0.5)) <= kCentreFraction);
      }
      stripe[static_cast<size_t>(s)] = std::move(out);
    }
  });
  for (const KeptPoints& s : stripe) kept.append(s);
  return kept;
}

std::optional<HeightMap> build_height_map(const KeptPoints& kept, const ModelParams& params,
                                          const std::vector<bool>& left_out) {
  HeightMap map;
  const Grid& grid = map.grid = kept.grid;
  map.count = cv::Mat::zeros(grid.rows, grid.cols, CV_32S);
  map.height = cv::Mat::zeros(grid.rows, grid.cols, CV_32F);
  int* count = map.count.ptr<int>();
  KeptPoints points;
  if (left_out.empty()) {
    points = kept;
  } else {
    points.reserve(kept.index.size());
    for (size_t k = 0; k < kept.index.size(); ++k)
      if (!left_out[static_cast<size_t>(kept.index[k])]) points.push_back(kept, k);
  }
  map.point_index = std::move(points.index);
  map.point_cell = std::move(points.cell);
  for (int cell : map.point_cell) ++count[cell];
  std::vector<int> counts;
  for (int cell = 0; cell < grid.rows * grid.cols; ++cell)
    if (count[cell] > 0) counts.push_back(count[cell]);
  if (counts.empty()) return std::nullopt;
  std::nth_element(counts.begin(), counts.begin() + counts.size() / 2, counts.end());
  const int median_count = counts[counts.size() / 2];
  std::vector<float> heights_by_cell = group_by_cell(points.height, points.central, &map);
  set_top_cluster_heights(&heights_by_cell, params, &map);
  close_sparse_cells(median_count, params, &map);
  return map;
}

std::vector<std::vector<cv::Point>> segment_components(const HeightMap& map, const ModelParams& params) {
  // 4-connected, split where heights jump. A stereo edge is a ramp over a few
  // cells (the matching windows smooth it) whose single steps may each stay
  // under `discontinuity`. So: (a) cores: components of
  // the cells no steeper than kSteepSlope, neighbours joined when their
  // heights differ by less than `discontinuity`; (b) the steep cells (ramps,
  // rims, seen sides) join the core they touch first (breadth first, the same
  // height rule); (c) steep cells no core reached (a thin object that is all
  // rim) form components by the plain rule; (d) touching components merge
  // when, across their shared boundary, the heights kEdgeRadius cells beyond
  // it on either side differ by less than `discontinuity` (the median over
  // the boundary): a small step within one object is no ramp between two;
  // (e) small fragments join a neighbour (merge_fragments); (f) a slender
  // wall standing on one lower segment's edge joins it (merge_walls).
  Segments segments = grow_segments(map, params);
  merge_across_edges(map, params, &segments);
  merge_fragments(map, params, &segments);
  merge_walls(map, params, &segments);
  const cv::Mat& label = segments.label;
  const int next_id = segments.count;
  std::vector<std::vector<cv::Point>> components;
  std::vector<int> component_of(static_cast<size_t>(next_id), -1);
  const cv::Rect& box = segments.box;
  for (int r = box.y; r < box.y + box.height; ++r)
    for (int c = box.x; c < box.x + box.width; ++c) {
      const int l = label.at<int>(r, c);
      if (l < 0) continue;
      int& index = component_of[static_cast<size_t>(segments.root(l))];
      if (index < 0) {
        index = static_cast<int>(components.size());
        components.emplace_back();
      }
      components[static_cast<size_t>(index)].emplace_back(c, r);
    }
  return components;
}

}  // namespace graspcell::model_detail
