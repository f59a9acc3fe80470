/// Step 1 of build_model: the platform plane (RANSAC and least-squares refit), and obstacle masking.
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Eigenvalues>
#include <opencv2/core/utility.hpp>

#include "model/model_internal.hpp"

namespace graspcell::model_detail {
namespace {

/// Candidate points scored per RANSAC hypothesis (a fixed, evenly strided subset).
constexpr size_t kRansacScoreSubset = 4000;
/// Platform candidates kept for RANSAC and the least-squares refit (an evenly
/// strided subset of the points near z_W = 0): 20k points fix a plane far
/// better than the stereo noise, at a tenth of the cost of all of them.
constexpr size_t kPlaneCandidates = 20000;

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
Plane ransac_plane(const std::vector<Eigen::Vector3f>& candidates, const ModelParams& params,
                   std::uint64_t seed) {
  Plane best;  // z_W = 0 unless the data say otherwise
  if (candidates.size() < 3) return best;
  const double threshold = 0.5 * params.platform_tolerance;
  const double min_nz = std::cos(params.max_platform_tilt);
  const size_t stride = std::max<size_t>(1, candidates.size() / kRansacScoreSubset);

  std::mt19937_64 rng(seed);
  const auto pick = [&]() { return candidates[static_cast<size_t>(rng() % candidates.size())].cast<double>(); };
  std::vector<Plane> hypotheses;
  hypotheses.reserve(static_cast<size_t>(std::max(0, params.ransac_iterations)));
  for (int it = 0; it < params.ransac_iterations; ++it) {
    const Eigen::Vector3d a = pick(), b = pick(), c = pick();
    Eigen::Vector3d n = (b - a).cross(c - a);
    const double norm = n.norm();
    if (norm < 1e-12) continue;
    n /= norm;
    if (n.z() < 0.0) n = -n;
    if (n.z() < min_nz) continue;
    hypotheses.push_back(Plane{n, -n.dot(a)});
  }
  // Inlier counts side by side (integers: the first best is as in one loop).
  std::vector<size_t> counts(hypotheses.size(), 0);
  cv::parallel_for_(cv::Range(0, static_cast<int>(hypotheses.size())), [&](const cv::Range& r) {
    for (int h = r.start; h < r.end; ++h) {
      size_t count = 0;
      for (size_t i = 0; i < candidates.size(); i += stride)
        if (std::abs(hypotheses[static_cast<size_t>(h)].height(candidates[i].cast<double>())) < threshold) ++count;
      counts[static_cast<size_t>(h)] = count;
    }
  });
  size_t best_count = 0;
  bool found = false;
  for (size_t h = 0; h < hypotheses.size(); ++h) {
    if (counts[h] > best_count) {
      best_count = counts[h];
      best = hypotheses[h];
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

/// True if p_W (world, m) lies inside `obstacle` grown by `grow` (m) on every
/// side (a mesh or compound shape by its vertices' bounding box).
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

}  // namespace

Plane fit_platform_plane(const PointCloudView& cloud, const Workspace& workspace, const ModelParams& params,
                         std::uint64_t seed) {
  const auto is_candidate = [&](const Eigen::Vector3f& p) {
    return std::abs(p.z()) < params.plane_search_band && workspace.contains(p.cast<double>());
  };
  // Counted, then picked, in stripes side by side: the picks are those of
  // one pass in cloud order (every keep_every-th candidate).
  constexpr int kStripes = 8;
  const size_t n = cloud.points_W.size();
  const auto stripe_begin = [&](int s) { return n * static_cast<size_t>(s) / kStripes; };
  std::vector<size_t> stripe_count(kStripes, 0);
  // Counted in a local: the stripes' counters share a cache line.
  cv::parallel_for_(cv::Range(0, kStripes), [&](const cv::Range& range) {
    for (int s = range.start; s < range.end; ++s) {
      size_t count = 0;
      for (size_t i = stripe_begin(s); i < stripe_begin(s + 1); ++i) count += is_candidate(cloud.points_W[i]) ? 1 : 0;
      stripe_count[static_cast<size_t>(s)] = count;
    }
  });
  std::vector<size_t> seen_before(kStripes + 1, 0);  // candidates in the stripes before s
  for (int s = 0; s < kStripes; ++s) seen_before[s + 1] = seen_before[s] + stripe_count[static_cast<size_t>(s)];
  const size_t near_plane = seen_before[kStripes];
  const size_t keep_every = std::max<size_t>(1, (near_plane + kPlaneCandidates - 1) / kPlaneCandidates);
  const auto picks_before = [&](size_t seen) { return (seen + keep_every - 1) / keep_every; };
  std::vector<Eigen::Vector3f> candidates(picks_before(near_plane));
  cv::parallel_for_(cv::Range(0, kStripes), [&](const cv::Range& range) {
    for (int s = range.start; s < range.end; ++s) {
      size_t seen = seen_before[static_cast<size_t>(s)];
      size_t out = picks_before(seen);
      for (size_t i = stripe_begin(s); i < stripe_begin(s + 1); ++i) {
        if (!is_candidate(cloud.points_W[i])) continue;
        if (seen++ % keep_every == 0) candidates[out++] = cloud.points_W[i];
      }
    }
  });
  return ransac_plane(candidates, params, seed);
}

bool inside_any_obstacle(const std::vector<ObstacleSpec>& obstacles, const Eigen::Vector3d& p_W, double grow) {
  for (const auto& obstacle : obstacles)
    if (inside_obstacle(obstacle, p_W, grow)) return true;
  return false;
}

}  // namespace graspcell::model_detail
