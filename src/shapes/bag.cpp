#include "shapes/bag.hpp"

#include <LinearMath/btConvexHullComputer.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/seeds.hpp"

namespace graspcell {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// Seeded lattice value in [-1, 1].
double lattice(std::int64_t x, std::int64_t y, std::int64_t z, std::uint64_t salt) {
  std::uint64_t h = splitmix64(salt ^ static_cast<std::uint64_t>(x));
  h = splitmix64(h ^ static_cast<std::uint64_t>(y));
  h = splitmix64(h ^ static_cast<std::uint64_t>(z));
  return static_cast<double>(h >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

/// Smooth value noise in [-1, 1] (trilinear with smoothstep weights).
double value_noise(const Eigen::Vector3d& p, std::uint64_t salt) {
  const Eigen::Vector3d f0 = p.array().floor();
  const Eigen::Vector3d f = p - f0;
  const Eigen::Vector3d w = f.array() * f.array() * (3.0 - 2.0 * f.array());
  const auto ix = static_cast<std::int64_t>(f0.x());
  const auto iy = static_cast<std::int64_t>(f0.y());
  const auto iz = static_cast<std::int64_t>(f0.z());
  double v[2][2][2];
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      for (int c = 0; c < 2; ++c) v[a][b][c] = lattice(ix + a, iy + b, iz + c, salt);
  auto lerp = [](double a, double b, double t) { return a + (b - a) * t; };
  const double x00 = lerp(v[0][0][0], v[1][0][0], w.x()), x10 = lerp(v[0][1][0], v[1][1][0], w.x());
  const double x01 = lerp(v[0][0][1], v[1][0][1], w.x()), x11 = lerp(v[0][1][1], v[1][1][1], w.x());
  return lerp(lerp(x00, x10, w.y()), lerp(x01, x11, w.y()), w.z());
}

/// Fold field in [-1, 1]: two-octave noise made ridged (outward folds where
/// the underlying noise crosses zero), the ridges rounded over
/// BagGeometry::fold_rounding of the noise's range so the film's folds are
/// soft, shifted so the mean is about 0.
double fold(const Eigen::Vector3d& p_O, std::uint64_t seed) {
  const Eigen::Vector3d x = p_O / BagGeometry::fold_size;
  const double g = 0.85 * value_noise(x, splitmix64(seed ^ 1)) +
                   0.15 * value_noise(2.1 * x + Eigen::Vector3d(17.3, 5.1, 9.7), splitmix64(seed ^ 2));
  const double r = BagGeometry::fold_rounding;
  return std::clamp(1.0 - 2.0 * (std::sqrt(g * g + r * r) - r) - 0.4, -1.0, 1.0);
}

/// Unit icosphere subdivided `level` times: vertices and CCW-outward triangles.
TriangleMesh icosphere(int level) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  TriangleMesh m;
  const double base[12][3] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                              {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (const auto& b : base) m.vertices.push_back(Eigen::Vector3d(b[0], b[1], b[2]).normalized());
  const int faces[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                            {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                            {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (const auto& f : faces) m.triangles.emplace_back(f[0], f[1], f[2]);
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      m.vertices.push_back((m.vertices[static_cast<std::size_t>(a)] + m.vertices[static_cast<std::size_t>(b)])
                               .normalized());
      const int i = static_cast<int>(m.vertices.size() - 1);
      mid.emplace(key, i);
      return i;
    };
    std::vector<Eigen::Vector3i> next;
    next.reserve(4 * m.triangles.size());
    for (const Eigen::Vector3i& f : m.triangles) {
      const int ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
      next.emplace_back(f[0], ab, ca);
      next.emplace_back(f[1], bc, ab);
      next.emplace_back(f[2], ca, bc);
      next.emplace_back(ab, bc, ca);
    }
    m.triangles = std::move(next);
  }
  return m;
}

/// The hull with its faces as vertex loops (CCW seen from outside).
struct HullFaces {
  PlaneHull hull;
  std::vector<std::vector<int>> faces;
};

HullFaces hull_with_faces(const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < 4) {
    throw std::invalid_argument("convex hull needs at least 4 points, got " + std::to_string(points.size()));
  }
  btConvexHullComputer hc;
  hc.compute(points[0].data(), static_cast<int>(sizeof(Eigen::Vector3d)), static_cast<int>(points.size()), 0, 0);
  HullFaces out;
  for (int i = 0; i < hc.vertices.size(); ++i) {
    out.hull.vertices.emplace_back(hc.vertices[i].x(), hc.vertices[i].y(), hc.vertices[i].z());
  }
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& v : out.hull.vertices) centre += v;
  centre /= std::max<std::size_t>(1, out.hull.vertices.size());
  double scale = 0.0;
  for (const Eigen::Vector3d& v : out.hull.vertices) scale = std::max(scale, (v - centre).norm());
  for (int f = 0; f < hc.faces.size(); ++f) {
    std::vector<int> loop;
    const btConvexHullComputer::Edge* first = &hc.edges[hc.faces[f]];
    const btConvexHullComputer::Edge* e = first;
    do {
      loop.push_back(e->getSourceVertex());
      e = e->getNextEdgeOfFace();
    } while (e != first && loop.size() <= static_cast<std::size_t>(hc.vertices.size()));
    // Newell's normal of the loop.
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < loop.size(); ++k) {
      const Eigen::Vector3d& a = out.hull.vertices[static_cast<std::size_t>(loop[k])];
      const Eigen::Vector3d& b = out.hull.vertices[static_cast<std::size_t>(loop[(k + 1) % loop.size()])];
      n += Eigen::Vector3d((a.y() - b.y()) * (a.z() + b.z()), (a.z() - b.z()) * (a.x() + b.x()),
                           (a.x() - b.x()) * (a.y() + b.y()));
      mean += a;
    }
    mean /= static_cast<double>(loop.size());
    if (n.norm() <= 0.0) continue;
    n.normalize();
    if (n.dot(mean - centre) < 0.0) {
      n = -n;
      std::reverse(loop.begin(), loop.end());
    }
    out.hull.planes.emplace_back(n.x(), n.y(), n.z(), n.dot(mean));
    out.faces.push_back(std::move(loop));
  }
  // A solid hull has its centre strictly inside every face plane.
  bool solid = out.hull.planes.size() >= 4 && scale > 0.0;
  for (const Eigen::Vector4d& pl : out.hull.planes) {
    solid = solid && pl.head<3>().dot(centre) - pl[3] < -1e-6 * scale;
  }
  if (!solid) throw std::invalid_argument("convex hull of " + std::to_string(points.size()) + " points spans no volume");
  return out;
}

/// The closed mesh of a hull (faces fanned into triangles).
void append_hull_mesh(const HullFaces& h, TriangleMesh& mesh) {
  const int base = static_cast<int>(mesh.vertices.size());
  mesh.vertices.insert(mesh.vertices.end(), h.hull.vertices.begin(), h.hull.vertices.end());
  for (const std::vector<int>& loop : h.faces) {
    for (std::size_t k = 1; k + 1 < loop.size(); ++k) {
      mesh.triangles.emplace_back(base + loop[0], base + loop[k], base + loop[k + 1]);
    }
  }
}

/// Unit directions (an icosphere of 42) and the factor by which to scale them
/// so that their hull contains the unit sphere.
const std::pair<std::vector<Eigen::Vector3d>, double>& sphere_directions() {
  static const std::pair<std::vector<Eigen::Vector3d>, double> dirs = [] {
    const TriangleMesh s = icosphere(1);
    double inradius = 1.0;
    for (const Eigen::Vector4d& pl : hull_with_faces(s.vertices).hull.planes) inradius = std::min(inradius, pl[3]);
    return std::make_pair(s.vertices, 1.0 / inradius);
  }();
  return dirs;
}

/// Distance along unit d from o (inside) to the hull's boundary.
double ray_to_hull(const PlaneHull& hull, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double t = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector4d& pl : hull.planes) {
    const double nd = pl.head<3>().dot(d);
    if (nd > 1e-12) t = std::min(t, (pl[3] - pl.head<3>().dot(o)) / nd);
  }
  return t;
}

}  // namespace

std::vector<Eigen::Vector3d> shape_surface_points(const ShapeSpec& shape, int cylinder_segments) {
  std::vector<Eigen::Vector3d> pts;
  switch (shape.kind) {
    case ShapeKind::Box: {
      const Eigen::Vector3d h = shape.size / 2;
      for (int k = 0; k < 8; ++k) {
        pts.emplace_back((k & 1 ? 1 : -1) * h.x(), (k & 2 ? 1 : -1) * h.y(), (k & 4 ? 1 : -1) * h.z());
      }
      break;
    }
    case ShapeKind::Cylinder: {
      if (cylinder_segments < 3) throw std::invalid_argument("cylinder needs >= 3 segments");
      // Circumscribed polygon, so its hull contains the round cylinder.
      const double r = shape.radius / std::cos(kPi / cylinder_segments);
      for (int i = 0; i < cylinder_segments; ++i) {
        const double a = 2.0 * kPi * i / cylinder_segments;
        for (const double z : {-shape.height / 2, shape.height / 2}) {
          pts.emplace_back(r * std::cos(a), r * std::sin(a), z);
        }
      }
      break;
    }
    case ShapeKind::Mesh:
      pts = shape.mesh.vertices;
      break;
    case ShapeKind::Compound:
      for (const ConvexPiece& piece : shape.pieces) pts.insert(pts.end(), piece.points.begin(), piece.points.end());
      break;
  }
  return pts;
}

PlaneHull plane_hull(const std::vector<Eigen::Vector3d>& points) { return hull_with_faces(points).hull; }

double hull_plane_distance(const PlaneHull& hull, const Eigen::Vector3d& p) {
  double d = -std::numeric_limits<double>::infinity();
  for (const Eigen::Vector4d& pl : hull.planes) d = std::max(d, pl.head<3>().dot(p) - pl[3]);
  return d;
}

namespace {

/// Vertices of the polytope {x : n_j·x <= h_j} that bounds `hull` in the
/// directions `dirs` (plus the six axes): a discrete-orientation polytope
/// containing it, with a bounded number of vertices.
std::vector<Eigen::Vector3d> dop_vertices(const PlaneHull& hull, std::vector<Eigen::Vector3d> dirs) {
  for (int a = 0; a < 3; ++a) {
    for (const double sign : {-1.0, 1.0}) dirs.push_back(sign * Eigen::Vector3d::Unit(a));
  }
  std::vector<double> h;
  for (const Eigen::Vector3d& n : dirs) {
    double best = -std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& v : hull.vertices) best = std::max(best, n.dot(v));
    h.push_back(best);
  }
  double scale = 0.0;
  for (const Eigen::Vector3d& v : hull.vertices) scale = std::max(scale, v.norm());
  const double tol = 1e-9 * std::max(scale, 1e-3);
  std::vector<Eigen::Vector3d> out;
  const std::size_t n = dirs.size();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      for (std::size_t k = j + 1; k < n; ++k) {
        Eigen::Matrix3d A;
        A.row(0) = dirs[i].transpose();
        A.row(1) = dirs[j].transpose();
        A.row(2) = dirs[k].transpose();
        if (std::abs(A.determinant()) < 1e-9) continue;
        const Eigen::Vector3d x = A.partialPivLu().solve(Eigen::Vector3d(h[i], h[j], h[k]));
        bool inside = true;
        for (std::size_t m = 0; m < n && inside; ++m) inside = dirs[m].dot(x) <= h[m] + tol;
        if (inside) out.push_back(x);
      }
    }
  }
  return out;
}

/// The item's hull (a many-vertex hull, e.g. a scanned mesh, replaced by the
/// polytope bounding it in 48 directions, to bound the cost), inflated by the
/// clearance `c` (m): its vertices swept by a polyhedral sphere that contains
/// the ball of radius c (rounded edges).
HullFaces inflated_hull(const ShapeSpec& item, double c) {
  PlaneHull item_hull = plane_hull(shape_surface_points(item));
  if (item_hull.vertices.size() > BagGeometry::max_item_vertices) {
    item_hull = plane_hull(dop_vertices(item_hull, sphere_directions().first));
  }
  auto sweep = [&](double radius) {
    if (!(radius > 0.0)) return hull_with_faces(item_hull.vertices);
    const std::vector<Eigen::Vector3d>& dirs = sphere_directions().first;
    std::vector<Eigen::Vector3d> swept;
    swept.reserve(item_hull.vertices.size() * dirs.size());
    for (const Eigen::Vector3d& v : item_hull.vertices) {
      for (const Eigen::Vector3d& u : dirs) swept.push_back(v + radius * u);
    }
    return hull_with_faces(swept);
  };
  HullFaces inflated = sweep(c * sphere_directions().second);
  // The hull computer's integer rounding can leave an item vertex a few um
  // closer than c to a face: widen the sweep until it does not.
  double radius = c * sphere_directions().second;
  for (int attempt = 0; c > 0.0 && attempt < 4; ++attempt) {
    double margin = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& v : item_hull.vertices) margin = std::min(margin, -hull_plane_distance(inflated.hull, v));
    if (margin >= c) break;
    radius *= (c / margin) * (1.0 + 1e-4);
    inflated = sweep(radius);
  }
  return inflated;
}

/// Shell: an icosphere mapped onto the inflated hull `H` along rays from its
/// vertex centroid `o` (directions stretched by the hull's half extents
/// `half` so triangles are roughly even), each vertex then moved along its ray
/// by the folds and the neck (top face at z_top; m, frame O).
TriangleMesh folded_shell(const PlaneHull& H, const Eigen::Vector3d& o, const Eigen::Vector3d& half, double z_top,
                          const BagSpec& bag) {
  const double c = bag.clearance;
  const double w = bag.wrinkle;
  const double level_f = std::ceil(std::log2(1.0515 * half.maxCoeff() / BagGeometry::target_edge));
  const int level = static_cast<int>(std::clamp(level_f, 3.0, 5.0));  // at most 20 480 triangles
  TriangleMesh shell = icosphere(level);
  const std::uint64_t seed = bag.seed;
  const double twist = 2.0 * kPi * static_cast<double>(splitmix64(seed ^ 3) >> 11) / 9007199254740992.0;
  for (Eigen::Vector3d& v : shell.vertices) {
    const Eigen::Vector3d d = half.cwiseProduct(v).normalized();
    const double r0 = ray_to_hull(H, o, d);
    const Eigen::Vector3d p0 = o + r0 * d;
    double disp = w * fold(p0, seed);
    double lift = 0.0;  // m the neck raises the point
    if (d.z() > 0.0) {
      const Eigen::Vector2d xy = (p0 - o).head<2>();
      const double s = xy.norm() / BagGeometry::neck_radius;
      const double top = std::clamp(1.0 - (z_top - p0.z()) / std::max(c, 1e-3), 0.0, 1.0);  // on the top face
      if (s < 1.0) lift = top * BagGeometry::neck_height * (1.0 - s) * (1.0 - s);
      // Gathered pleats converging on the neck.
      if (s < BagGeometry::pleat_reach) {
        const double phi = std::atan2(xy.y(), xy.x());
        const double env = std::sin(kPi * s / BagGeometry::pleat_reach);
        disp += BagGeometry::pleat_depth * top * w * env * std::cos(BagGeometry::neck_pleats * phi + twist + 2.0 * s);
      }
    }
    disp = std::max(disp, -w);
    v = p0 + (disp + lift / std::max(d.z(), 0.3)) * d;
  }
  return shell;
}

/// Loose film: one or two flat flaps (a bag's sealed corners) sticking out
/// low at the sides of hull `H` (vertex centroid `o`, lowest z `lo_z`),
/// added to `shell` and, each a convex piece, to `bag.pieces`.
void add_flaps(const PlaneHull& H, const Eigen::Vector3d& o, double lo_z, TriangleMesh& shell, BagSpec& bag) {
  const double c = bag.clearance;
  const double w = bag.wrinkle;
  const std::uint64_t seed = bag.seed;
  std::mt19937_64 rng(splitmix64(seed ^ 4));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int n_flaps = 1 + static_cast<int>(rng() % 2);
  const double phi0 = 2.0 * kPi * unit(rng);
  const double inset = std::min(0.001, w);
  const double t = BagGeometry::flap_thickness;
  for (int k = 0; k < n_flaps; ++k) {
    const double phi = k == 0 ? phi0 : phi0 + kPi + (unit(rng) - 0.5) * 1.2;
    const Eigen::Vector3d e(std::cos(phi), std::sin(phi), 0.0);
    const Eigen::Vector3d side(-std::sin(phi), std::cos(phi), 0.0);
    double s_e = -std::numeric_limits<double>::infinity();
    double t_lo = std::numeric_limits<double>::infinity(), t_hi = -t_lo;
    for (const Eigen::Vector3d& v : H.vertices) {
      s_e = std::max(s_e, e.dot(v - o));
      t_lo = std::min(t_lo, side.dot(v - o));
      t_hi = std::max(t_hi, side.dot(v - o));
    }
    const double length = BagGeometry::flap_length_min +
                          (BagGeometry::flap_length_max - BagGeometry::flap_length_min) * unit(rng);
    const double root_half = std::min(0.3 * (t_hi - t_lo), 0.025);
    const double tip_half = root_half * (0.3 + 0.4 * unit(rng));
    const double t_mid = 0.5 * (t_lo + t_hi);
    // Root at the item's bottom level, tip drooping half the clearance: clear
    // of the platform the bag rests on, so the camera sees it.
    const double z_root = lo_z + c;
    const double z_tip = lo_z + 0.5 * c;
    std::vector<Eigen::Vector3d> slab;
    for (const double a : {-1.0, 1.0}) {
      for (const double dz : {0.0, t}) {
        const Eigen::Vector3d base(o.x(), o.y(), 0.0);
        slab.push_back(base + (s_e - inset) * e + (t_mid + a * root_half) * side + Eigen::Vector3d(0, 0, z_root + dz));
        slab.push_back(base + (s_e + length) * e + (t_mid + a * tip_half) * side + Eigen::Vector3d(0, 0, z_tip + dz));
      }
    }
    const HullFaces flap = hull_with_faces(slab);
    append_hull_mesh(flap, shell);
    bag.pieces.push_back(ConvexPiece{flap.hull.vertices});
  }
}

}  // namespace

void build_bag(const ShapeSpec& item, BagSpec& bag) {
  const double c = bag.clearance;
  const double w = bag.wrinkle;
  if (!(c >= 0.0 && w >= 0.0)) throw std::invalid_argument("bag clearance and wrinkle must be >= 0");
  const HullFaces inflated = inflated_hull(item, c);
  const PlaneHull& H = inflated.hull;

  Eigen::Vector3d o = Eigen::Vector3d::Zero();
  Eigen::Vector3d lo = H.vertices[0], hi = H.vertices[0];
  for (const Eigen::Vector3d& v : H.vertices) {
    o += v;
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  o /= static_cast<double>(H.vertices.size());
  const Eigen::Vector3d half = (hi - lo) / 2;

  TriangleMesh shell = folded_shell(H, o, half, hi.z(), bag);
  bag.pieces.clear();
  bag.pieces.push_back(ConvexPiece{H.vertices});
  add_flaps(H, o, lo.z(), shell, bag);
  bag.shell = std::move(shell);
}

}  // namespace graspcell
