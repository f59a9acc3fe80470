#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <utility>

#include "core/errors.hpp"
#include "shapes/convex.hpp"
#include "shapes/mesh.hpp"

namespace graspcell {
namespace {

/// Rejects OFF and PLY files whose header declares more vertices or faces
/// than the triangle limit, or than the file's size could hold: assimp
/// allocates the declared counts up front (fuzz_mesh_off ran out of memory
/// on a 20-byte file declaring a billion vertices).
void check_declared_counts(const std::filesystem::path& file) {
  std::string extension = file.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension != ".off" && extension != ".ply") return;
  std::ifstream in(file, std::ios::binary);
  std::string head(4096, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<size_t>(in.gcount()));
  const double file_size = static_cast<double>(std::filesystem::file_size(file));
  // Smallest bytes a vertex and a face can take in any encoding of the format.
  constexpr double kMinVertexBytes = 6.0, kMinFaceBytes = 4.0;
  double vertices = 0.0, faces = 0.0;
  if (extension == ".off") {
    // The counts follow the keyword (OFF, COFF, NOFF, ...), possibly on the
    // same line with no space (fuzz_mesh_off: "OFF888...8" was read by
    // assimp as a 95-digit vertex count).
    std::string text = head;
    const size_t keyword = text.find("OFF");
    if (keyword != std::string::npos && keyword < 4) text.replace(0, keyword + 3, " ");
    std::istringstream counts(text);
    counts >> vertices >> faces;
  } else {
    std::istringstream words(head);
    std::string line;
    while (std::getline(words, line) && line.rfind("end_header", 0) != 0) {
      std::istringstream fields(line);
      std::string keyword, name;
      double count = 0.0;
      if (fields >> keyword >> name >> count && keyword == "element") {
        if (name == "vertex") vertices = count;
        if (name == "face") faces = count;
      }
    }
  }
  if (!(vertices >= 0.0) || !(faces >= 0.0) || faces > static_cast<double>(Limits::max_mesh_triangles) ||
      vertices > 3.0 * static_cast<double>(Limits::max_mesh_triangles))
    throw InputError(file, 0, "", "header declares " + detail::fmt(vertices) + " vertices and " + detail::fmt(faces) +
                                      " faces: over the limit of " + std::to_string(Limits::max_mesh_triangles) +
                                      " triangles");
  if (vertices * kMinVertexBytes + faces * kMinFaceBytes > file_size)
    throw InputError(file, 0, "", "truncated: header declares " + detail::fmt(vertices) + " vertices and " +
                                      detail::fmt(faces) + " faces, more than the file's " +
                                      detail::fmt(file_size) + " bytes can hold");
}

/// Throws why assimp could not read `file` (`error`: its message): no
/// triangles, or assimp's own reason.
[[noreturn]] void throw_unreadable(const std::filesystem::path& file, const std::string& error) {
  // Post-processing rejects a file of bare vertices; read it again, only
  // validated, to say so (a fresh importer: fuzz_mesh_off crashed assimp
  // re-reading a bad file with the first one).
  Assimp::Importer raw_importer;
  raw_importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* raw = raw_importer.ReadFile(file.string(), aiProcess_ValidateDataStructure);
  bool has_faces = false;
  for (unsigned m = 0; raw != nullptr && m < raw->mNumMeshes; ++m) {
    for (unsigned f = 0; f < raw->mMeshes[m]->mNumFaces; ++f) {
      has_faces = has_faces || raw->mMeshes[m]->mFaces[f].mNumIndices >= 3;
    }
  }
  const bool validated_without_faces =
      raw == nullptr && std::string(raw_importer.GetErrorString()).find("contains no faces") != std::string::npos;
  if ((raw != nullptr && !has_faces) || validated_without_faces)
    throw InputError(file, 0, "", "mesh has no triangles (faces)");
  throw InputError(file, 0, "", "assimp cannot read the mesh: " + error);
}

/// Every triangle of `scene`'s meshes, vertices multiplied by `scale` and
/// welded by exact position. Throws InputError (no triangles, too many,
/// non-finite vertex, face index out of range).
TriangleMesh welded_mesh(const aiScene* scene, const std::filesystem::path& file, double scale) {
  // Weld by exact position: formats with per-face normals (STL) duplicate
  // vertices, which would make a closed mesh look open.
  TriangleMesh mesh;
  std::map<std::array<double, 3>, int> index_of;
  long triangles = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* in = scene->mMeshes[m];
    for (unsigned f = 0; f < in->mNumFaces; ++f) {
      if (in->mFaces[f].mNumIndices == 3) ++triangles;
    }
  }
  if (triangles == 0) throw InputError(file, 0, "", "mesh has no triangles (faces)");
  if (triangles > Limits::max_mesh_triangles) {
    throw InputError(file, 0, "", "mesh has " + std::to_string(triangles) + " triangles, over the limit of " +
                                      std::to_string(Limits::max_mesh_triangles));
  }
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* in = scene->mMeshes[m];
    std::vector<int> welded(in->mNumVertices);
    for (unsigned v = 0; v < in->mNumVertices; ++v) {
      const aiVector3D& p = in->mVertices[v];
      const std::array<double, 3> key{scale * p.x, scale * p.y, scale * p.z};
      if (!std::isfinite(key[0]) || !std::isfinite(key[1]) || !std::isfinite(key[2])) {
        throw InputError(file, 0, "", "mesh has a non-finite vertex coordinate");
      }
      const auto [it, inserted] = index_of.emplace(key, static_cast<int>(mesh.vertices.size()));
      if (inserted) mesh.vertices.emplace_back(key[0], key[1], key[2]);
      welded[v] = it->second;
    }
    for (unsigned f = 0; f < in->mNumFaces; ++f) {
      const aiFace& face = in->mFaces[f];
      if (face.mNumIndices != 3) continue;
      for (unsigned k = 0; k < 3; ++k) {
        if (face.mIndices[k] >= in->mNumVertices) throw InputError(file, 0, "", "mesh has a face index out of range");
      }
      const Eigen::Vector3i t(welded[face.mIndices[0]], welded[face.mIndices[1]], welded[face.mIndices[2]]);
      if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;  // degenerate after welding
      mesh.triangles.push_back(t);
    }
  }
  if (mesh.triangles.empty()) throw InputError(file, 0, "", "mesh has no triangles (faces) of non-zero size");
  return mesh;
}

/// Throws InputError if `mesh` extends over Limits::max_extent along an axis.
void check_extent(const TriangleMesh& mesh, const std::filesystem::path& file, double scale) {
  using detail::fmt;
  Eigen::Vector3d lo = mesh.vertices.front();
  Eigen::Vector3d hi = lo;
  for (const auto& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Eigen::Vector3d extent = hi - lo;
  for (int axis = 0; axis < 3; ++axis) {
    if (extent[axis] > Limits::max_extent) {
      throw InputError(file, 0, "",
                       "mesh extent " + fmt(extent[axis]) + " m along " + "xyz"[axis] + " (after scale " +
                           fmt(scale) + ") exceeds the limit of " + fmt(Limits::max_extent) +
                           " m; check the scale and units");
    }
  }
}

}  // namespace

TriangleMesh load_mesh(const std::filesystem::path& file, double scale) {
  using detail::fmt;
  if (!std::isfinite(scale) || scale <= 0.0) {
    throw InputError(file, 0, "", "mesh scale " + fmt(scale) + " is out of range: must be > 0");
  }
  std::error_code ec;
  const auto status = std::filesystem::status(file, ec);
  if (!std::filesystem::exists(status)) throw InputError(file, 0, "", "file not found");
  if (!std::filesystem::is_regular_file(status)) throw InputError(file, 0, "", "not a regular file");

  check_declared_counts(file);
  Assimp::Importer importer;
  // Coordinates are taken as written, in frame O (z up), for every format:
  // assimp would otherwise rotate a Z_UP COLLADA file to y up.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  // ValidateDataStructure runs first and rejects out-of-range face indices,
  // which the other steps would otherwise trip over (assimp aborts: found by
  // fuzz_mesh_off, regression case in tests/scene/mesh_test.cpp).
  const aiScene* scene = importer.ReadFile(file.string(), aiProcess_ValidateDataStructure | aiProcess_Triangulate |
                                                              aiProcess_JoinIdenticalVertices |
                                                              aiProcess_PreTransformVertices);
  if (scene == nullptr) throw_unreadable(file, importer.GetErrorString());
  TriangleMesh mesh = welded_mesh(scene, file, scale);
  check_extent(mesh, file, scale);
  return mesh;
}

double mesh_volume(const TriangleMesh& mesh) {
  double six_volume = 0.0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[static_cast<size_t>(t[0])];
    const Eigen::Vector3d& b = mesh.vertices[static_cast<size_t>(t[1])];
    const Eigen::Vector3d& c = mesh.vertices[static_cast<size_t>(t[2])];
    six_volume += a.dot(b.cross(c));
  }
  return six_volume / 6.0;
}

long mesh_open_edges(const TriangleMesh& mesh) {
  std::map<std::pair<int, int>, int> uses;
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[k];
      const int b = t[(k + 1) % 3];
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  }
  long bad = 0;
  for (const auto& [edge, count] : uses) {
    if (count != 2) ++bad;
  }
  return bad;
}

double shape_volume(const ShapeSpec& shape) {
  switch (shape.kind) {
    case ShapeKind::Box:
      return shape.size.prod();
    case ShapeKind::Cylinder:
      return EIGEN_PI * shape.radius * shape.radius * shape.height;
    case ShapeKind::Mesh:
      return std::abs(mesh_volume(shape.mesh));
    case ShapeKind::Compound:
      return mesh_volume(pieces_mesh(shape.pieces));
  }
  return 0.0;
}

}  // namespace graspcell
