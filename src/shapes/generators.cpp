#include "shapes/generators.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>

#include "shapes/convex.hpp"

namespace graspcell {

namespace {

constexpr double kPi = 3.14159265358979323846;

/// Uniform in [0, 1) from the top 53 bits (portable, unlike std's distributions).
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

std::string num(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", v);
  return buffer;
}

Eigen::Vector3d on_circle(double r, double angle, double z) {
  return Eigen::Vector3d(r * std::cos(angle), r * std::sin(angle), z);
}

/// Points of a frustum between an m-gon of radius r0 at z0 and of r1 at z1.
std::vector<Eigen::Vector3d> frustum(double r0, double r1, int m, double z0, double z1) {
  std::vector<Eigen::Vector3d> points;
  for (int k = 0; k < m; ++k) {
    const double a = 2.0 * kPi * k / m;
    points.push_back(on_circle(r0, a, z0));
    points.push_back(on_circle(r1, a, z1));
  }
  return points;
}

/// Points of a regular `m`-gon prism of circumradius r from z0 to z1.
std::vector<Eigen::Vector3d> prism(double r, int m, double z0, double z1) { return frustum(r, r, m, z0, z1); }

std::vector<Eigen::Vector3d> box_points(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 8; ++i) {
    points.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  }
  return points;
}

ShapeSpec compound(const std::string& generator, std::vector<ConvexPiece> pieces) {
  ShapeSpec s;
  s.kind = ShapeKind::Compound;
  s.generator = generator;
  s.pieces = std::move(pieces);
  finish_compound(s);
  return s;
}

}  // namespace

void finish_compound(ShapeSpec& shape) { shape.mesh = pieces_mesh(shape.pieces); }

ShapeSpec make_shattered_cylinder(const ShatteredCylinderParams& p) {
  require(p.radius > 0.0 && p.height > 0.0, "shattered_cylinder: radius and height must be > 0");
  require(p.wall >= 0.0 && p.wall < p.radius, "shattered_cylinder: wall " + num(p.wall) + " must be in [0, radius)");
  require(p.wedges >= 3 && p.wedges <= 64, "shattered_cylinder: wedges must be in [3, 64]");
  require(p.break_depth >= 0.0 && p.break_depth <= 0.9, "shattered_cylinder: break_depth must be in [0, 0.9]");
  std::mt19937_64 rng(p.seed);
  const double h2 = p.height / 2;
  const double top_min = h2 - p.break_depth * p.height;
  // Heights of the break at the wedges' boundaries; the first reaches the full height.
  std::vector<double> corner(static_cast<size_t>(p.wedges));
  for (double& t : corner) t = top_min + (h2 - top_min) * uniform01(rng);
  corner[0] = h2;
  const bool solid = p.wall == 0.0;
  const double r_in = solid ? 0.0 : p.radius - p.wall;
  const double z_base = solid ? -h2 + 0.5 * (top_min + h2) : -h2;  // a solid one keeps an intact disc below
  const int arc_samples = std::max(1, static_cast<int>(std::ceil(2.0 * kPi / p.wedges / (kPi / 18.0))));
  std::vector<ConvexPiece> pieces;
  if (solid) pieces.push_back(make_piece(prism(p.radius, p.wedges * arc_samples, -h2, z_base)));
  for (int w = 0; w < p.wedges; ++w) {
    const double a0 = 2.0 * kPi * w / p.wedges, a1 = 2.0 * kPi * (w + 1) / p.wedges;
    // Each side of a boundary gets its own break height, so the rim is stepped.
    const double t0 = corner[static_cast<size_t>(w)];
    const double t1 = w + 1 < p.wedges ? top_min + (h2 - top_min) * uniform01(rng) : corner[0] - 0.3 * (h2 - top_min);
    std::vector<Eigen::Vector3d> points;
    for (int k = 0; k <= arc_samples; ++k) {
      const double f = static_cast<double>(k) / arc_samples;
      const double a = a0 + f * (a1 - a0);
      const double t = t0 + f * (t1 - t0);
      points.push_back(on_circle(p.radius, a, z_base));
      points.push_back(on_circle(p.radius, a, t));
      if (!solid) {
        points.push_back(on_circle(r_in, a, z_base));
        points.push_back(on_circle(r_in, a, t));
      }
    }
    if (solid) {
      points.emplace_back(0.0, 0.0, z_base);
      points.emplace_back(0.0, 0.0, std::min(t0, t1));
    }
    pieces.push_back(make_piece(points));
  }
  return compound("shattered_cylinder", std::move(pieces));
}

ShapeSpec make_blob(const BlobParams& p) {
  require(p.size.minCoeff() > 0.0, "blob: size must be > 0");
  require(p.roughness >= 0.0 && p.roughness <= 0.5, "blob: roughness must be in [0, 0.5]");
  require(p.points >= 8 && p.points <= 2000, "blob: points must be in [8, 2000]");
  std::mt19937_64 rng(p.seed);
  const Eigen::Vector3d semi = p.size / 2;
  const double z_cut = -0.6;  // of the semi-axis: the flat face it rests on
  std::vector<Eigen::Vector3d> points;
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < p.points; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / p.points;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double factor = 1.0 + p.roughness * (2.0 * uniform01(rng) - 1.0);
    Eigen::Vector3d u(r * std::cos(golden * i), r * std::sin(golden * i), z);
    u *= factor;
    u.z() = std::max(u.z(), z_cut);
    points.push_back(u.cwiseProduct(semi));
  }
  // Fit the hull's bounding box to `size`, centred at O.
  Eigen::Vector3d lo = points.front(), hi = lo;
  for (const auto& q : points) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  for (auto& q : points) q = (q - (lo + hi) / 2).cwiseProduct(p.size.cwiseQuotient(hi - lo));
  return compound("blob", {make_piece(points)});
}

ShapeSpec make_l_bracket(const LBracketParams& p) {
  require(p.size.minCoeff() > 0.0, "l_bracket: size must be > 0");
  require(p.thickness > 0.0 && p.thickness < std::min(p.size.x(), p.size.z()),
          "l_bracket: thickness " + num(p.thickness) + " must be in (0, min(size x, size z))");
  const Eigen::Vector3d h = p.size / 2;
  std::vector<ConvexPiece> pieces;
  pieces.push_back(make_piece(box_points(-h, Eigen::Vector3d(h.x(), h.y(), -h.z() + p.thickness))));
  pieces.push_back(make_piece(
      box_points(Eigen::Vector3d(-h.x(), -h.y(), -h.z() + p.thickness), Eigen::Vector3d(-h.x() + p.thickness, h.y(), h.z()))));
  return compound("l_bracket", std::move(pieces));
}

ShapeSpec make_tube(const TubeParams& p) {
  require(p.radius > 0.0 && p.height > 0.0, "tube: radius and height must be > 0");
  require(p.wall > 0.0 && p.wall < p.radius, "tube: wall " + num(p.wall) + " must be in (0, radius)");
  require(p.segments >= 3 && p.segments <= 256, "tube: segments must be in [3, 256]");
  const double r_in = p.radius - p.wall, h2 = p.height / 2;
  std::vector<ConvexPiece> pieces;
  for (int k = 0; k < p.segments; ++k) {
    const double a0 = 2.0 * kPi * k / p.segments, a1 = 2.0 * kPi * (k + 1) / p.segments;
    std::vector<Eigen::Vector3d> points;
    for (const double a : {a0, a1}) {
      for (const double r : {r_in, p.radius}) {
        points.push_back(on_circle(r, a, -h2));
        points.push_back(on_circle(r, a, h2));
      }
    }
    pieces.push_back(make_piece(points));
  }
  return compound("tube", std::move(pieces));
}

ShapeSpec make_bottle(const BottleParams& p) {
  require(p.radius > 0.0 && p.height > 0.0, "bottle: radius and height must be > 0");
  require(p.neck_radius > 0.0 && p.neck_radius <= p.radius, "bottle: neck_radius must be in (0, radius]");
  require(p.neck_height > 0.0 && p.shoulder_height > 0.0 && p.neck_height + p.shoulder_height < p.height,
          "bottle: neck_height and shoulder_height must be > 0 with neck_height + shoulder_height < height");
  require(p.segments >= 3 && p.segments <= 256, "bottle: segments must be in [3, 256]");
  const double h2 = p.height / 2;
  const double z_shoulder = h2 - p.neck_height - p.shoulder_height, z_neck = h2 - p.neck_height;
  std::vector<ConvexPiece> pieces;
  pieces.push_back(make_piece(prism(p.radius, p.segments, -h2, z_shoulder)));
  pieces.push_back(make_piece(frustum(p.radius, p.neck_radius, p.segments, z_shoulder, z_neck)));
  pieces.push_back(make_piece(prism(p.neck_radius, p.segments, z_neck, h2)));
  return compound("bottle", std::move(pieces));
}

}  // namespace graspcell
