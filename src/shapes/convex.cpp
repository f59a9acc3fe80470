#include "shapes/convex.hpp"

#include <LinearMath/btConvexHullComputer.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>

#include "shapes/mesh.hpp"

namespace graspcell {

namespace {

double extent_of(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d lo = points.front(), hi = lo;
  for (const auto& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).maxCoeff();
}

}  // namespace

namespace {

/// Bullet's hull (btConvexHullComputer): exact on coordinates quantised to
/// ~1e-4 of the extent, fast. Fills `candidates` with the indices of the
/// input points it keeps as vertices and returns its approximate volume.
double bullet_hull(const std::vector<Eigen::Vector3d>& points, std::vector<int>* candidates) {
  if (points.size() < 4) return 0.0;
  std::vector<double> coords;
  coords.reserve(3 * points.size());
  for (const auto& p : points) coords.insert(coords.end(), {p.x(), p.y(), p.z()});
  btConvexHullComputer hull;
  hull.compute(coords.data(), static_cast<int>(3 * sizeof(double)), static_cast<int>(points.size()), 0, 0);
  const int nv = hull.vertices.size();
  if (nv < 4 || hull.original_vertex_index.size() != nv) return 0.0;
  if (candidates != nullptr) {
    candidates->clear();
    for (int i = 0; i < nv; ++i) candidates->push_back(hull.original_vertex_index[i]);
  }
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (int i = 0; i < nv; ++i) centroid += points[static_cast<size_t>(hull.original_vertex_index[i])];
  centroid /= nv;
  double six_volume = 0.0;
  for (int f = 0; f < hull.faces.size(); ++f) {
    std::vector<int> polygon;
    const btConvexHullComputer::Edge* first = &hull.edges[hull.faces[f]];
    const btConvexHullComputer::Edge* e = first;
    do {
      polygon.push_back(hull.original_vertex_index[e->getSourceVertex()]);
      e = e->getNextEdgeOfFace();
    } while (e != first && polygon.size() <= static_cast<size_t>(nv));
    for (size_t k = 1; k + 1 < polygon.size(); ++k) {
      const Eigen::Vector3d a = points[static_cast<size_t>(polygon[0])] - centroid;
      const Eigen::Vector3d b = points[static_cast<size_t>(polygon[k])] - centroid;
      const Eigen::Vector3d c = points[static_cast<size_t>(polygon[k + 1])] - centroid;
      six_volume += std::abs(a.dot(b.cross(c)));
    }
  }
  return six_volume / 6.0;
}

/// Indices of four points of `pts` spanning a tetrahedron: the lowest x, the
/// point farthest from it, the one farthest from their line, the one farthest
/// from their plane. Throws std::invalid_argument if they span no volume.
std::array<int, 4> initial_tetrahedron(const std::vector<Eigen::Vector3d>& pts, double extent, double eps) {
  const int n = static_cast<int>(pts.size());
  int i0 = 0;
  for (int i = 1; i < n; ++i) {
    if (pts[static_cast<size_t>(i)].x() < pts[static_cast<size_t>(i0)].x()) i0 = i;
  }
  auto far_from = [&](auto distance) {
    int best = -1;
    double best_d = -1.0;
    for (int i = 0; i < n; ++i) {
      const double d = distance(pts[static_cast<size_t>(i)]);
      if (d > best_d) {
        best_d = d;
        best = i;
      }
    }
    return std::make_pair(best, best_d);
  };
  const Eigen::Vector3d p0 = pts[static_cast<size_t>(i0)];
  const auto [i1, d1] = far_from([&](const Eigen::Vector3d& p) { return (p - p0).norm(); });
  const Eigen::Vector3d u = (pts[static_cast<size_t>(i1)] - p0).normalized();
  const auto [i2, d2] = far_from([&](const Eigen::Vector3d& p) { return (p - p0).cross(u).norm(); });
  const Eigen::Vector3d w = (pts[static_cast<size_t>(i2)] - p0).cross(u).normalized();
  const auto [i3, d3] = far_from([&](const Eigen::Vector3d& p) { return std::abs((p - p0).dot(w)); });
  if (!(d1 > eps && d2 > eps && d3 > 1e-9 * extent)) {
    throw std::invalid_argument("convex_hull: the points span no volume");
  }
  return {i0, i1, i2, i3};
}

/// Incremental 3D hull in double precision over `points` (few hundred at
/// most, Bullet's candidates): a point within `eps` of a face's plane is not
/// outside it. Triangles CCW seen from outside.
TriangleMesh exact_hull(const std::vector<Eigen::Vector3d>& pts) {
  const double extent = extent_of(pts);
  const double eps = 1e-12 * std::max(extent, 1e-300);
  const int n = static_cast<int>(pts.size());
  const auto [i0, i1, i2, i3] = initial_tetrahedron(pts, extent, eps);
  const Eigen::Vector3d inside = (pts[static_cast<size_t>(i0)] + pts[static_cast<size_t>(i1)] +
                                  pts[static_cast<size_t>(i2)] + pts[static_cast<size_t>(i3)]) /
                                 4;

  struct Face {
    int a, b, c;
    Eigen::Vector3d n;
    double d;
    bool alive;
  };
  std::vector<Face> faces;
  auto add_face = [&](int a, int b, int c) {
    Eigen::Vector3d nrm = (pts[static_cast<size_t>(b)] - pts[static_cast<size_t>(a)])
                              .cross(pts[static_cast<size_t>(c)] - pts[static_cast<size_t>(a)]);
    if (nrm.dot(inside - pts[static_cast<size_t>(a)]) > 0.0) {
      std::swap(b, c);
      nrm = -nrm;
    }
    nrm.normalize();
    faces.push_back(Face{a, b, c, nrm, nrm.dot(pts[static_cast<size_t>(a)]), true});
  };
  add_face(i0, i1, i2);
  add_face(i0, i1, i3);
  add_face(i0, i2, i3);
  add_face(i1, i2, i3);
  std::vector<std::pair<int, int>> edges;
  for (int i = 0; i < n; ++i) {
    if (i == i0 || i == i1 || i == i2 || i == i3) continue;
    const Eigen::Vector3d& p = pts[static_cast<size_t>(i)];
    edges.clear();
    for (Face& f : faces) {
      if (!f.alive || f.n.dot(p) - f.d <= eps) continue;
      f.alive = false;
      edges.emplace_back(f.a, f.b);
      edges.emplace_back(f.b, f.c);
      edges.emplace_back(f.c, f.a);
    }
    if (edges.empty()) continue;
    // Horizon: directed edges of the removed faces whose reverse was not removed.
    std::sort(edges.begin(), edges.end());
    for (const auto& [a, b] : edges) {
      if (!std::binary_search(edges.begin(), edges.end(), std::make_pair(b, a))) add_face(a, b, i);
    }
  }
  TriangleMesh mesh;
  std::vector<int> index(static_cast<size_t>(n), -1);
  for (const Face& f : faces) {
    if (!f.alive) continue;
    Eigen::Vector3i t;
    const int v[3] = {f.a, f.b, f.c};
    for (int k = 0; k < 3; ++k) {
      int& slot = index[static_cast<size_t>(v[k])];
      if (slot < 0) {
        slot = static_cast<int>(mesh.vertices.size());
        mesh.vertices.push_back(pts[static_cast<size_t>(v[k])]);
      }
      t[k] = slot;
    }
    mesh.triangles.push_back(t);
  }
  return mesh;
}

}  // namespace

TriangleMesh convex_hull(const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < 4) {
    throw std::invalid_argument("convex_hull: needs at least 4 points, got " + std::to_string(points.size()));
  }
  // Bullet narrows the points to its hull's vertices (cheap); the exact hull
  // of those decides faces and vertices in double precision.
  std::vector<int> candidates;
  bullet_hull(points, &candidates);
  std::vector<Eigen::Vector3d> subset;
  if (candidates.size() >= 4) {
    std::sort(candidates.begin(), candidates.end());
    for (const int i : candidates) subset.push_back(points[static_cast<size_t>(i)]);
  } else {
    subset = points;
  }
  TriangleMesh mesh = exact_hull(subset);
  const double extent = extent_of(mesh.vertices);
  const double volume = mesh_volume(mesh);
  if (!(volume > 1e-12 * extent * extent * extent)) {
    throw std::invalid_argument("convex_hull: the points span no volume (hull volume " + std::to_string(volume) +
                                " m^3)");
  }
  return mesh;
}

ConvexPiece make_piece(const std::vector<Eigen::Vector3d>& points) {
  return ConvexPiece{convex_hull(points).vertices};
}

namespace {

/// A closed convex hull's triangles with their outward unit normals.
struct HullFaces {
  std::vector<std::array<Eigen::Vector3d, 3>> corners;
  std::vector<Eigen::Vector3d> normals;
  double eps = 0.0;  ///< planes' rounding tolerance, 1e-12 of the extent (as exact_hull)
};

HullFaces hull_faces(const TriangleMesh& hull) {
  HullFaces f;
  f.eps = 1e-12 * extent_of(hull.vertices);
  for (const auto& t : hull.triangles) {
    const std::array<Eigen::Vector3d, 3> c = {hull.vertices[static_cast<size_t>(t[0])],
                                              hull.vertices[static_cast<size_t>(t[1])],
                                              hull.vertices[static_cast<size_t>(t[2])]};
    f.corners.push_back(c);
    f.normals.push_back((c[1] - c[0]).cross(c[2] - c[0]).normalized());
  }
  return f;
}

/// Closest point to p on the triangle abc (Ericson, Real-Time Collision
/// Detection, 5.1.5).
Eigen::Vector3d closest_on_triangle(const Eigen::Vector3d& p, const std::array<Eigen::Vector3d, 3>& t) {
  const Eigen::Vector3d &a = t[0], &b = t[1], &c = t[2];
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

/// Distance from p to the hull. Outside it (some plane more than eps below
/// p) the distance to any face is at least the hull's, and the closest face
/// has p above its plane, so the faces with p above or within eps of their
/// planes (which keeps a vertex's own faces despite rounding) are searched.
double distance_to(const HullFaces& f, const Eigen::Vector3d& p) {
  auto height = [&](size_t k) { return f.normals[k].dot(p - f.corners[k][0]); };
  bool outside = false;
  for (size_t k = 0; k < f.normals.size() && !outside; ++k) outside = height(k) > f.eps;
  if (!outside) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < f.normals.size(); ++k) {
    if (height(k) >= -f.eps) best = std::min(best, (p - closest_on_triangle(p, f.corners[k])).norm());
  }
  return best;
}

std::vector<Eigen::Vector3d> subset_of(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& indices) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(indices.size());
  for (const int i : indices) out.push_back(points[static_cast<size_t>(i)]);
  return out;
}

}  // namespace

double hull_distance(const TriangleMesh& hull, const Eigen::Vector3d& p) { return distance_to(hull_faces(hull), p); }

SimplifiedHull simplified_hull(const std::vector<Eigen::Vector3d>& points, int max_vertices, double max_error) {
  if (max_vertices < 4) {
    throw std::invalid_argument("simplified_hull: max_vertices must be >= 4, got " + std::to_string(max_vertices));
  }
  if (!(max_error >= 0.0)) {
    throw std::invalid_argument("simplified_hull: max_error must be >= 0 m, got " + std::to_string(max_error));
  }
  const std::vector<Eigen::Vector3d> vertices = convex_hull(points).vertices;
  const double extent = extent_of(vertices);
  const auto seed = initial_tetrahedron(vertices, extent, 1e-12 * extent);
  std::vector<int> chosen(seed.begin(), seed.end());
  std::vector<char> used(vertices.size(), 0);
  for (const int i : chosen) used[static_cast<size_t>(i)] = 1;
  // Then the extreme vertices along +-x, +-y, +-z (the bounding box's faces).
  for (int axis = 0; axis < 3; ++axis) {
    for (const double sign : {-1.0, 1.0}) {
      int best = 0;
      for (size_t i = 1; i < vertices.size(); ++i) {
        if (sign * vertices[i][axis] > sign * vertices[static_cast<size_t>(best)][axis]) best = static_cast<int>(i);
      }
      if (used[static_cast<size_t>(best)] || static_cast<int>(chosen.size()) >= max_vertices) continue;
      chosen.push_back(best);
      used[static_cast<size_t>(best)] = 1;
    }
  }
  // The hull only grows, so a vertex once within max_error stays within it.
  std::vector<double> distance(vertices.size(), std::numeric_limits<double>::infinity());
  TriangleMesh hull = exact_hull(subset_of(vertices, chosen));
  while (static_cast<int>(chosen.size()) < max_vertices) {
    const HullFaces faces = hull_faces(hull);
    int farthest = -1;
    for (size_t i = 0; i < vertices.size(); ++i) {
      if (used[i] || distance[i] <= max_error) continue;
      distance[i] = distance_to(faces, vertices[i]);
      if (distance[i] > max_error && (farthest < 0 || distance[i] > distance[static_cast<size_t>(farthest)])) {
        farthest = static_cast<int>(i);
      }
    }
    if (farthest < 0) break;
    chosen.push_back(farthest);
    used[static_cast<size_t>(farthest)] = 1;
    hull = exact_hull(subset_of(vertices, chosen));
  }
  SimplifiedHull out;
  const HullFaces faces = hull_faces(hull);
  for (const auto& v : vertices) out.max_distance = std::max(out.max_distance, distance_to(faces, v));
  out.hull = std::move(hull);
  return out;
}

TriangleMesh pieces_mesh(const std::vector<ConvexPiece>& pieces) {
  TriangleMesh out;
  for (const ConvexPiece& piece : pieces) {
    const TriangleMesh hull = convex_hull(piece.points);
    const int base = static_cast<int>(out.vertices.size());
    out.vertices.insert(out.vertices.end(), hull.vertices.begin(), hull.vertices.end());
    for (const auto& t : hull.triangles) out.triangles.push_back(t + Eigen::Vector3i::Constant(base));
  }
  return out;
}

std::vector<ConvexPiece> pieces_from_components(const TriangleMesh& mesh) {
  // Union-find over vertices joined by triangles.
  std::vector<int> parent(mesh.vertices.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](int v) {
    while (parent[static_cast<size_t>(v)] != v) {
      parent[static_cast<size_t>(v)] = parent[static_cast<size_t>(parent[static_cast<size_t>(v)])];
      v = parent[static_cast<size_t>(v)];
    }
    return v;
  };
  std::vector<char> used(mesh.vertices.size(), 0);
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) used[static_cast<size_t>(t[k])] = 1;
    const int a = root(t[0]);
    for (int k = 1; k < 3; ++k) {
      const int b = root(t[k]);
      if (a != b) parent[static_cast<size_t>(std::max(a, b))] = std::min(a, b);
    }
  }
  std::vector<int> component_of_root(mesh.vertices.size(), -1);
  std::vector<std::vector<Eigen::Vector3d>> groups;
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    if (!used[v]) continue;
    const int r = root(static_cast<int>(v));
    int& c = component_of_root[static_cast<size_t>(r)];
    if (c < 0) {
      c = static_cast<int>(groups.size());
      groups.emplace_back();
    }
    groups[static_cast<size_t>(c)].push_back(mesh.vertices[v]);
  }
  std::vector<ConvexPiece> pieces;
  for (const auto& g : groups) {
    try {
      pieces.push_back(make_piece(g));
    } catch (const std::invalid_argument&) {
      // A flat or tiny component carries no volume.
    }
  }
  return pieces;
}

// Columns are offset by an irrational fraction of a cell to miss edges.
std::vector<Eigen::Vector3d> solid_voxel_centres(const TriangleMesh& mesh, double h) {
  Eigen::Vector3d lo = mesh.vertices.front(), hi = lo;
  for (const auto& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Eigen::Vector2d origin = lo.head<2>() + Eigen::Vector2d(0.5 + 1e-4 * std::sqrt(2.0), 0.5 + 1e-4 * std::sqrt(3.0)) * h;
  const int nx = std::max(1, static_cast<int>(std::ceil((hi.x() - lo.x()) / h)));
  const int ny = std::max(1, static_cast<int>(std::ceil((hi.y() - lo.y()) / h)));
  std::vector<std::vector<double>> hits(static_cast<size_t>(nx) * static_cast<size_t>(ny));
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[static_cast<size_t>(t[0])];
    const Eigen::Vector3d& b = mesh.vertices[static_cast<size_t>(t[1])];
    const Eigen::Vector3d& c = mesh.vertices[static_cast<size_t>(t[2])];
    const double area2 = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
    if (std::abs(area2) < 1e-300) continue;  // vertical triangle: no z crossing
    const double x0 = std::min({a.x(), b.x(), c.x()}), x1 = std::max({a.x(), b.x(), c.x()});
    const double y0 = std::min({a.y(), b.y(), c.y()}), y1 = std::max({a.y(), b.y(), c.y()});
    const int i0 = std::max(0, static_cast<int>(std::ceil((x0 - origin.x()) / h)));
    const int i1 = std::min(nx - 1, static_cast<int>(std::floor((x1 - origin.x()) / h)));
    const int j0 = std::max(0, static_cast<int>(std::ceil((y0 - origin.y()) / h)));
    const int j1 = std::min(ny - 1, static_cast<int>(std::floor((y1 - origin.y()) / h)));
    for (int i = i0; i <= i1; ++i) {
      for (int j = j0; j <= j1; ++j) {
        const double px = origin.x() + i * h, py = origin.y() + j * h;
        const double wa = ((b.x() - px) * (c.y() - py) - (c.x() - px) * (b.y() - py)) / area2;
        const double wb = ((c.x() - px) * (a.y() - py) - (a.x() - px) * (c.y() - py)) / area2;
        const double wc = 1.0 - wa - wb;
        if (wa < 0.0 || wb < 0.0 || wc < 0.0) continue;
        hits[static_cast<size_t>(i) * static_cast<size_t>(ny) + static_cast<size_t>(j)].push_back(
            wa * a.z() + wb * b.z() + wc * c.z());
      }
    }
  }
  std::vector<Eigen::Vector3d> solid;
  const int nz = std::max(1, static_cast<int>(std::ceil((hi.z() - lo.z()) / h)));
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      auto& z = hits[static_cast<size_t>(i) * static_cast<size_t>(ny) + static_cast<size_t>(j)];
      if (z.size() < 2) continue;
      std::sort(z.begin(), z.end());
      for (int k = 0; k < nz; ++k) {
        const double pz = lo.z() + (k + 0.5) * h;
        const auto crossings = std::upper_bound(z.begin(), z.end(), pz) - z.begin();
        if (crossings % 2 == 1) solid.emplace_back(origin.x() + i * h, origin.y() + j * h, pz);
      }
    }
  }
  return solid;
}


namespace {

using Polygon3 = std::vector<Eigen::Vector3d>;

/// A part of the solid: the mesh's surface inside the part's cells (clipped
/// polygons, caps omitted: the hull of a planar cap is the hull of its
/// boundary) and the solid voxel centres inside it.
struct Part {
  std::vector<Polygon3> surface;
  std::vector<Eigen::Vector3d> solid;
  double hull_volume = 0.0;
  bool valid = false;
};

/// Hull volume of a part, from the corners of at most ~kScorePolygons of its
/// polygons (every k-th): an estimate that keeps the cut search fast on scans
/// of 10^4+ triangles; the final pieces use every polygon.
constexpr size_t kScorePolygons = 400;

void finish(Part& part) {
  std::vector<Eigen::Vector3d> points;
  const size_t stride = std::max<size_t>(1, part.surface.size() / kScorePolygons);
  for (size_t i = 0; i < part.surface.size(); i += stride) {
    points.insert(points.end(), part.surface[i].begin(), part.surface[i].end());
  }
  part.hull_volume = bullet_hull(points, nullptr);
  part.valid = part.hull_volume > 0.0;
}

/// Sutherland-Hodgman: the part of `poly` with sign * (n.x - d) <= 0.
Polygon3 clip(const Polygon3& poly, const Eigen::Vector3d& n, double d, double sign) {
  Polygon3 out;
  const size_t m = poly.size();
  for (size_t i = 0; i < m; ++i) {
    const Eigen::Vector3d& a = poly[i];
    const Eigen::Vector3d& b = poly[(i + 1) % m];
    const double fa = sign * (n.dot(a) - d), fb = sign * (n.dot(b) - d);
    if (fa <= 0.0) out.push_back(a);
    if ((fa < 0.0 && fb > 0.0) || (fa > 0.0 && fb < 0.0)) out.push_back(a + (fa / (fa - fb)) * (b - a));
  }
  return out;
}

void split(const Part& part, const Eigen::Vector3d& n, double d, Part& below, Part& above) {
  below = Part{};
  above = Part{};
  for (const auto& poly : part.surface) {
    Polygon3 lo = clip(poly, n, d, 1.0), hi = clip(poly, n, d, -1.0);
    if (lo.size() >= 3) below.surface.push_back(std::move(lo));
    if (hi.size() >= 3) above.surface.push_back(std::move(hi));
  }
  for (const auto& p : part.solid) (n.dot(p) <= d ? below : above).solid.push_back(p);
  finish(below);
  finish(above);
}

ConvexPiece simplified_piece(const std::vector<Eigen::Vector3d>& points, const DecompositionParams& params) {
  return ConvexPiece{simplified_hull(points, params.max_hull_vertices, params.max_hull_error).hull.vertices};
}

/// The best of `cut_positions` cuts over the middle half of each principal
/// axis of `part`'s solid cells: the two valid halves of least total hull
/// volume, in `best_below` and `best_above`. False if no cut gives two.
bool best_cut(const Part& part, int cut_positions, Part& best_below, Part& best_above) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : part.solid) mean += p;
  mean /= static_cast<double>(part.solid.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : part.solid) cov += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  double best_score = std::numeric_limits<double>::infinity();
  for (int axis = 2; axis >= 0; --axis) {
    const Eigen::Vector3d n = eig.eigenvectors().col(axis);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto& p : part.solid) {
      lo = std::min(lo, n.dot(p));
      hi = std::max(hi, n.dot(p));
    }
    for (int k = 0; k < cut_positions; ++k) {
      const double f = 0.25 + 0.5 * (k + 0.5) / cut_positions;
      Part below, above;
      split(part, n, lo + f * (hi - lo), below, above);
      if (!below.valid || !above.valid) continue;
      const double score = below.hull_volume + above.hull_volume;
      if (score < best_score) {
        best_score = score;
        best_below = std::move(below);
        best_above = std::move(above);
      }
    }
  }
  return std::isfinite(best_score);
}

}  // namespace

std::vector<ConvexPiece> decompose_mesh(const TriangleMesh& mesh, const DecompositionParams& params) {
  if (mesh.vertices.size() < 4) throw std::invalid_argument("decompose_mesh: mesh needs at least 4 vertices");
  if (params.max_hull_vertices < 4 || !(params.max_hull_error >= 0.0)) {
    throw std::invalid_argument("decompose_mesh: needs max_hull_vertices >= 4 and max_hull_error >= 0 m, got " +
                                std::to_string(params.max_hull_vertices) + " and " +
                                std::to_string(params.max_hull_error));
  }
  const double volume = mesh_volume(mesh);
  if (mesh_open_edges(mesh) > 0 || !(volume > 0.0) || params.max_pieces <= 1) {
    return {simplified_piece(mesh.vertices, params)};
  }

  const double h = extent_of(mesh.vertices) / std::max(4, params.voxels);
  const double cell_volume = h * h * h;
  std::vector<Part> parts(1);
  for (const auto& t : mesh.triangles) {
    parts[0].surface.push_back({mesh.vertices[static_cast<size_t>(t[0])], mesh.vertices[static_cast<size_t>(t[1])],
                                mesh.vertices[static_cast<size_t>(t[2])]});
  }
  parts[0].solid = solid_voxel_centres(mesh, h);
  finish(parts[0]);
  auto excess = [&](const Part& p) { return p.hull_volume - cell_volume * static_cast<double>(p.solid.size()); };

  std::vector<char> unsplittable(1, 0);
  while (static_cast<int>(parts.size()) < params.max_pieces) {
    int worst = -1;
    for (size_t i = 0; i < parts.size(); ++i) {
      if (unsplittable[i] || parts[i].solid.size() < 2) continue;
      if (worst < 0 || excess(parts[i]) > excess(parts[static_cast<size_t>(worst)])) worst = static_cast<int>(i);
    }
    if (worst < 0 || excess(parts[static_cast<size_t>(worst)]) <= params.max_excess * volume) break;
    const Part& part = parts[static_cast<size_t>(worst)];

    Part best_below, best_above;
    if (!best_cut(part, params.cut_positions, best_below, best_above)) {
      unsplittable[static_cast<size_t>(worst)] = 1;
      continue;
    }
    parts[static_cast<size_t>(worst)] = std::move(best_below);
    unsplittable[static_cast<size_t>(worst)] = 0;
    parts.push_back(std::move(best_above));
    unsplittable.push_back(0);
  }

  std::vector<ConvexPiece> pieces;
  for (const Part& part : parts) {
    if (!part.valid) continue;
    std::vector<Eigen::Vector3d> points;
    for (const auto& poly : part.surface) points.insert(points.end(), poly.begin(), poly.end());
    try {
      pieces.push_back(simplified_piece(points, params));
    } catch (const std::invalid_argument&) {
      // a sliver that spans no volume in double precision
    }
  }
  if (pieces.empty()) pieces.push_back(simplified_piece(mesh.vertices, params));
  return pieces;
}

}  // namespace graspcell
