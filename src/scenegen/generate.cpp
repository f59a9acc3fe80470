#include "scenegen/generate.hpp"

#include <assimp/Importer.hpp>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/data_dir.hpp"
#include "core/errors.hpp"
#include "core/params.hpp"
#include "shapes/generators.hpp"
#include "shapes/mesh.hpp"

namespace graspcell {

namespace fs = std::filesystem;

const std::vector<std::string>& generator_kinds() {
  static const std::vector<std::string> kinds{"box",  "cylinder", "shattered_cylinder", "blob",
                                              "l_bracket", "tube", "bottle"};
  return kinds;
}

namespace {

constexpr double kPi = 3.14159265358979323846;

// The workcell of scenes/demo.yaml: platform 0.6 x 0.6 m, camera 0.75 m
// above its centre looking down. Objects apart are placed with their
// footprint circles inside a rectangle that both cameras see whole up to
// kSeenHeight above the platform: 0.40 x 0.32 m about the centre, or less
// for a rig that does not see all of that (placement_area).
constexpr double kPlaceHalfX = 0.20;
constexpr double kPlaceHalfY = 0.16;
constexpr double kSeenHeight = 0.15;      ///< m above the platform
constexpr double kMinPlaceHalf = 0.05;    ///< m: a rig that sees less is an error
constexpr double kGap = 0.012;            ///< m between footprint circles (>= 1 cm after rounding)
constexpr int kLayouts = 50;              ///< layouts drawn before objects are said not to fit apart
constexpr int kPlacementAttempts = 500;   ///< random centres tried per object and layout
constexpr double kDropClearance = 0.002;  ///< m above the platform (or the pile) before settling
constexpr double kPileJitter = 0.005;     ///< m, xy jitter of a pile's objects
constexpr double kPileGap = 0.003;        ///< m between a pile's objects and layers
constexpr int kPileLayer = 3;             ///< objects in a pile's bottom ring
constexpr double kCameraHeight = 0.75;    ///< m, the camera above the platform top
constexpr double kNearestSeen = 0.3;      ///< m above the platform: the top of the disparity range
constexpr double kFarthestSeen = 3.0;     ///< x kCameraHeight: the bottom of the disparity range

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  /// Uniform in [0, 1) from the top 53 bits (portable formula).
  double unit() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  /// Uniform integer in [0, n).
  std::size_t index(std::size_t n) { return static_cast<std::size_t>(unit() * static_cast<double>(n)); }
  std::uint64_t bits() { return engine_(); }

 private:
  std::mt19937_64 engine_;
};

/// Rounded to 10 µm (5 decimals), the precision written to the file.
double mm5(double v) { return std::round(v * 1e5) / 1e5; }

std::string num(double v, int decimals = 5) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  std::string s = buffer;
  // Trim trailing zeros (keep one digit after the point).
  while (s.size() > 2 && s.back() == '0' && s[s.size() - 2] != '.') s.pop_back();
  if (s == "-0.0") s = "0.0";
  return s;
}

/// The numbers of `v` as written, each with num().
std::vector<std::string> nums(const Eigen::VectorXd& v, int decimals = 5) {
  std::vector<std::string> out;
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(num(v[i], decimals));
  return out;
}

/// One `key: value` of a flow mapping: a scalar (plain, or double-quoted for
/// a path) or a flow sequence of scalars. Numbers are given as written
/// (num()), so the file holds exactly the rounded values placement used.
struct Field {
  std::string key;
  std::vector<std::string> values;  ///< one scalar, or the sequence's items
  bool sequence = false;
  bool quoted = false;
};

Field scalar(std::string key, std::string value) { return {std::move(key), {std::move(value)}, false, false}; }
Field quoted(std::string key, std::string value) { return {std::move(key), {std::move(value)}, false, true}; }
Field sequence(std::string key, std::vector<std::string> values) { return {std::move(key), std::move(values), true, false}; }

void emit_value(YAML::Emitter& out, const Field& field) {
  if (field.sequence) {
    out << YAML::Flow << YAML::BeginSeq;
    for (const auto& v : field.values) out << v;
    out << YAML::EndSeq;
  } else if (field.quoted) {
    out << YAML::DoubleQuoted << field.values.front();
  } else {
    out << field.values.front();
  }
}

/// `fields` as a flow mapping (`{a: 1, b: [2, 3]}`).
void emit_flow_map(YAML::Emitter& out, const std::vector<Field>& fields) {
  out << YAML::Flow << YAML::BeginMap;
  for (const Field& f : fields) {
    out << YAML::Key << f.key << YAML::Value;
    emit_value(out, f);
  }
  out << YAML::EndMap;
}

InputError option_error(const std::string& option, const std::string& message) {
  return InputError("", 0, option, message);
}

/// One object to write: its shape fields and the geometry placement needs.
struct Item {
  std::string kind;          ///< generator kind or mesh file stem
  std::vector<Field> shape;  ///< the `shape:` mapping
  Field mass;                ///< `density: ..` or `mass: ..`
  TriangleMesh surface;      ///< in frame O, for footprint and bounding sphere (empty for box / cylinder)
  Eigen::Vector3d box{0, 0, 0};  ///< box full extents (box kind)
  double radius = 0.0, height = 0.0;  ///< cylinder kind
};

/// How an object's lengths are drawn: scaled by `scale`, thin or not (GenerateOptions).
struct Sizing {
  double scale = 1.0;
  bool thin = false;
};

/// A box, cylinder or one of the solid generators, its parameters drawn from `rng`.
Item make_solid_item(const std::string& kind, const Sizing& z, Rng& rng) {
  const double k = z.scale;
  Item it;
  it.kind = kind;
  if (kind == "box") {
    // The narrower side fits every shipped gripper (max opening 0.08 m or more).
    it.box = Eigen::Vector3d(mm5(k * rng.uniform(0.03, 0.06)), mm5(k * rng.uniform(0.03, 0.09)),
                             mm5(k * (z.thin ? rng.uniform(0.002, 0.006) : rng.uniform(0.04, 0.10))));
    it.shape = {scalar("type", "box"), sequence("size", nums(it.box))};
  } else if (kind == "cylinder") {
    it.radius = mm5(k * rng.uniform(0.015, 0.03));
    it.height = mm5(k * (z.thin ? rng.uniform(0.003, 0.008) : rng.uniform(0.04, 0.12)));
    it.shape = {scalar("type", "cylinder"), scalar("radius", num(it.radius)), scalar("height", num(it.height))};
  } else if (kind == "blob") {
    BlobParams p;
    p.size = Eigen::Vector3d(mm5(k * rng.uniform(0.03, 0.06)), mm5(k * rng.uniform(0.03, 0.08)),
                             mm5(k * (z.thin ? rng.uniform(0.006, 0.012) : rng.uniform(0.04, 0.08))));
    p.roughness = std::round(rng.uniform(0.05, 0.25) * 100) / 100;
    p.seed = rng.bits() >> 1;
    it.surface = make_blob(p).mesh;
    it.shape = {scalar("type", "blob"), sequence("size", nums(p.size)), scalar("roughness", num(p.roughness, 2)),
                scalar("seed", std::to_string(p.seed))};
  } else if (kind == "l_bracket") {
    LBracketParams p;
    p.size = Eigen::Vector3d(mm5(k * rng.uniform(0.05, 0.09)), mm5(k * rng.uniform(0.025, 0.05)),
                             mm5(k * rng.uniform(0.04, 0.08)));
    p.thickness = mm5(k * (z.thin ? rng.uniform(0.002, 0.004) : rng.uniform(0.006, 0.012)));
    it.surface = make_l_bracket(p).mesh;
    it.shape = {scalar("type", "l_bracket"), sequence("size", nums(p.size)), scalar("thickness", num(p.thickness))};
  }
  return it;
}

/// A shattered cylinder, tube or bottle, its parameters drawn from `rng`.
Item make_round_item(const std::string& kind, const Sizing& z, Rng& rng) {
  const double k = z.scale;
  Item it;
  it.kind = kind;
  if (kind == "shattered_cylinder") {
    ShatteredCylinderParams p;
    p.radius = mm5(k * rng.uniform(0.018, 0.03));
    p.height = mm5(k * rng.uniform(0.05, 0.13));
    const bool solid = rng.unit() < 0.5 && !z.thin;  // a thin one is hollow
    p.wall = solid ? 0.0 : mm5(k * (z.thin ? rng.uniform(0.001, 0.002) : rng.uniform(0.003, 0.006)));
    p.wedges = 6 + static_cast<int>(rng.index(7));
    p.break_depth = std::round(rng.uniform(0.2, 0.5) * 100) / 100;
    p.seed = rng.bits() >> 1;
    it.surface = make_shattered_cylinder(p).mesh;
    it.shape = {scalar("type", "shattered_cylinder"), scalar("radius", num(p.radius)), scalar("height", num(p.height)),
                scalar("wall", num(p.wall)), scalar("wedges", std::to_string(p.wedges)),
                scalar("break_depth", num(p.break_depth, 2)), scalar("seed", std::to_string(p.seed))};
  } else if (kind == "tube") {
    TubeParams p;
    p.radius = mm5(k * rng.uniform(0.015, 0.03));
    p.height = mm5(k * rng.uniform(0.04, 0.12));
    p.wall = mm5(k * (z.thin ? rng.uniform(0.001, 0.002) : rng.uniform(0.003, 0.006)));
    it.surface = make_tube(p).mesh;
    it.shape = {scalar("type", "tube"), scalar("radius", num(p.radius)), scalar("height", num(p.height)),
                scalar("wall", num(p.wall))};
  } else if (kind == "bottle") {
    BottleParams p;
    p.radius = mm5(k * rng.uniform(0.018, 0.03));
    p.height = mm5(k * rng.uniform(0.08, 0.15));
    p.neck_radius = mm5(p.radius * rng.uniform(0.3, 0.5));
    p.neck_height = mm5(p.height * rng.uniform(0.15, 0.25));
    p.shoulder_height = mm5(p.height * rng.uniform(0.15, 0.25));
    it.surface = make_bottle(p).mesh;
    it.shape = {scalar("type", "bottle"), scalar("radius", num(p.radius)), scalar("height", num(p.height)),
                scalar("neck_radius", num(p.neck_radius)), scalar("neck_height", num(p.neck_height)),
                scalar("shoulder_height", num(p.shoulder_height))};
  }
  return it;
}

/// A procedural object of generator kind `kind`: its density, its sizing
/// (each part drawn only when `options` asks for it, so that scenes without
/// them are drawn as before), then its parameters, drawn from `rng`.
Item make_item(const std::string& kind, const GenerateOptions& options, Rng& rng) {
  const double density = mm5(rng.uniform(300.0, 800.0));
  Sizing sizing;
  sizing.scale = options.scale_min < options.scale_max ? rng.uniform(options.scale_min, options.scale_max)
                                                       : options.scale_min;
  sizing.thin = options.thin_fraction > 0.0 && rng.unit() < options.thin_fraction;
  const bool round = kind == "shattered_cylinder" || kind == "tube" || kind == "bottle";
  Item it = round ? make_round_item(kind, sizing, rng) : make_solid_item(kind, sizing, rng);
  it.mass = scalar("density", num(density, 1));
  return it;
}

/// Points bounding an item in frame O (mesh vertices, or box / cylinder corners).
std::vector<Eigen::Vector3d> hull_points(const Item& it) {
  if (!it.surface.vertices.empty()) return it.surface.vertices;
  std::vector<Eigen::Vector3d> points;
  if (it.box.prod() > 0.0) {
    for (int i = 0; i < 8; ++i) {
      points.emplace_back((i & 1 ? 0.5 : -0.5) * it.box.x(), (i & 2 ? 0.5 : -0.5) * it.box.y(),
                          (i & 4 ? 0.5 : -0.5) * it.box.z());
    }
  } else {
    for (int k = 0; k < 64; ++k) {
      const double a = 2 * kPi * k / 64;
      for (const double z : {-it.height / 2, it.height / 2})
        points.emplace_back(it.radius * std::cos(a), it.radius * std::sin(a), z);
    }
  }
  return points;
}

/// Where points lie (m, in the points' frame): the centre of their x-y
/// bounding box, the radius of the circle about it that holds them all, and
/// their lowest and highest z.
struct Extent {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 0.0, lo_z = 0.0, hi_z = 0.0;
};

Extent extent_of(const std::vector<Eigen::Vector3d>& points) {
  const double inf = std::numeric_limits<double>::infinity();
  Extent e;
  e.lo_z = inf;
  e.hi_z = -inf;
  Eigen::Vector2d lo(inf, inf), hi(-inf, -inf);
  for (const auto& p : points) {
    e.lo_z = std::min(e.lo_z, p.z());
    e.hi_z = std::max(e.hi_z, p.z());
    lo = lo.cwiseMin(p.head<2>());
    hi = hi.cwiseMax(p.head<2>());
  }
  e.centre = (lo + hi) / 2;
  for (const auto& p : points) e.radius = std::max(e.radius, (p.head<2>() - e.centre).norm());
  return e;
}

struct MeshFile {
  fs::path path;
  fs::path collision;  ///< sibling collision_vhacd.obj, or empty
};

std::vector<MeshFile> list_meshes(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw option_error("--mesh-dir", dir.string() + " is not a directory");
  Assimp::Importer importer;
  std::vector<fs::path> files;
  for (auto it = fs::recursive_directory_iterator(dir, fs::directory_options::skip_permission_denied, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (!it->is_regular_file(ec)) continue;
    const fs::path& p = it->path();
    if (p.filename() == "collision_vhacd.obj" || p.extension().empty()) continue;
    if (importer.IsExtensionSupported(p.extension().string())) files.push_back(fs::absolute(p).lexically_normal());
  }
  std::sort(files.begin(), files.end());
  std::vector<MeshFile> out;
  for (const auto& f : files) {
    MeshFile m{f, {}};
    if (fs::is_regular_file(f.parent_path() / "collision_vhacd.obj", ec)) m.collision = f.parent_path() / "collision_vhacd.obj";
    out.push_back(m);
  }
  if (out.empty()) throw option_error("--mesh-dir", "no mesh file that assimp reads in " + dir.string());
  return out;
}

/// The name of mesh `file` under `dir`: its folder's when it has one of its
/// own (YCB's <Name>/textured_simple_reoriented.obj), else its stem.
std::string mesh_name(const fs::path& file, const fs::path& dir) {
  const bool own_folder = (fs::absolute(dir) / "x").lexically_normal().parent_path() != file.parent_path();
  return own_folder ? file.parent_path().filename().string() : file.stem().string();
}

/// The meshes of `dir` drawn from: those named in `names` (each must name
/// one), or all when `names` is empty.
std::vector<MeshFile> drawn_meshes(const fs::path& dir, const std::vector<std::string>& names) {
  std::vector<MeshFile> all = list_meshes(dir);
  if (names.empty()) return all;
  std::vector<MeshFile> out;
  for (const MeshFile& m : all)
    if (std::find(names.begin(), names.end(), mesh_name(m.path, dir)) != names.end()) out.push_back(m);
  for (const std::string& name : names) {
    const bool found =
        std::any_of(out.begin(), out.end(), [&](const MeshFile& m) { return mesh_name(m.path, dir) == name; });
    if (!found) throw option_error("--mesh-names", "no mesh named '" + name + "' in " + dir.string());
  }
  return out;
}

/// `file` under `dir` drawn as an object, named by mesh_name.
Item mesh_item(const MeshFile& file, const fs::path& dir, std::map<fs::path, TriangleMesh>& cache) {
  auto found = cache.find(file.path);
  if (found == cache.end()) {
    TriangleMesh mesh;
    try {
      mesh = load_mesh(file.path, 1.0);
    } catch (const InputError& e) {
      throw option_error("--mesh-dir", file.path.string() + ": " + e.message());
    }
    found = cache.emplace(file.path, std::move(mesh)).first;
  }
  Item it;
  it.kind = mesh_name(file.path, dir);
  it.surface = found->second;
  it.shape = {scalar("type", "mesh"), quoted("file", file.path.string())};
  if (!file.collision.empty()) it.shape.push_back(quoted("collision", file.collision.string()));
  // A closed mesh has a volume for `density`; an open one gets a mass.
  it.mass = mesh_open_edges(it.surface) == 0 && mesh_volume(it.surface) > 0.0 ? scalar("density", "500.0")
                                                                               : scalar("mass", "0.2");
  return it;
}

/// A uniformly distributed rotation (Shoemake 1992) as [x, y, z, w].
Eigen::Vector4d random_quaternion(Rng& rng) {
  const double u1 = rng.unit(), u2 = rng.unit(), u3 = rng.unit();
  const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
  return Eigen::Vector4d(a * std::sin(2 * kPi * u2), a * std::cos(2 * kPi * u2), b * std::sin(2 * kPi * u3),
                         b * std::cos(2 * kPi * u3));
}

/// Where objects apart are placed (m, world x and y): footprint circles
/// inside centre_x +- half_x, +-half_y.
struct PlacementArea {
  double centre_x = 0.0;
  double half_x = kPlaceHalfX;
  double half_y = kPlaceHalfY;
};

/// The default area if the rig's two cameras (the right one at +baseline
/// in x) see all of it up to `height` above the platform (m), else the part
/// they both see there, no larger than the default.
PlacementArea placement_area(double focal_length, double baseline, double height = kSeenHeight) {
  const double z = kCameraHeight - height;
  const double half_w = 0.5 * generated_image_width * z / focal_length;
  const double half_h = 0.5 * generated_image_height * z / focal_length;
  const double lo = baseline - half_w, hi = half_w;  // x seen by both cameras
  PlacementArea a;
  if (lo <= -a.half_x && hi >= a.half_x && half_h >= a.half_y) return a;
  a.centre_x = 0.5 * (lo + hi);
  a.half_x = std::min(a.half_x, 0.5 * (hi - lo));
  a.half_y = std::min(a.half_y, half_h);
  return a;
}

/// A focal length as written: "600", not "600.0", for whole pixels.
std::string focal_length_text(double focal_length) {
  std::string text = num(focal_length, 3);
  if (text.size() > 2 && text.compare(text.size() - 2, 2, ".0") == 0) text.resize(text.size() - 2);
  return text;
}

void check_options(const GenerateOptions& options) {
  if (options.objects < 1 || options.objects > Limits::max_objects) {
    throw option_error("--objects", std::to_string(options.objects) + " is out of range: must be in [1, " +
                                        std::to_string(Limits::max_objects) + "]");
  }
  if (!(options.bagged_fraction >= 0.0 && options.bagged_fraction <= 1.0)) {
    throw option_error("--bagged", num(options.bagged_fraction) + " is out of range: must be in [0, 1]");
  }
  if (!(options.mesh_fraction >= 0.0 && options.mesh_fraction <= 1.0)) {
    throw option_error("--mesh-fraction", num(options.mesh_fraction) + " is out of range: must be in [0, 1]");
  }
  if (!options.mesh_names.empty() && options.mesh_dir.empty()) {
    throw option_error("--mesh-names", "given without --mesh-dir: there is no mesh to choose from");
  }
  if (!(options.focal_length > 0.0 && options.focal_length <= 1e4)) {
    throw option_error("--focal-length", num(options.focal_length) + " is out of range: must be in (0, 10000] px");
  }
  if (!(options.baseline > 0.0 && options.baseline <= 1.0)) {
    throw option_error("--baseline", num(options.baseline) + " is out of range: must be in (0, 1] m");
  }
  if (const auto problem = generated_rig_problem(options.focal_length, options.baseline)) {
    throw option_error(problem->baseline ? "--baseline" : "--focal-length", problem->message);
  }
  const auto in_scale = [](double v) { return v >= generated_scale_min && v <= generated_scale_max; };
  if (!in_scale(options.scale_min) || !in_scale(options.scale_max) || options.scale_min > options.scale_max) {
    throw option_error("--scale", num(options.scale_min) + "," + num(options.scale_max) +
                                      " is out of range: need min <= max, each in [" + num(generated_scale_min, 1) +
                                      ", " + num(generated_scale_max, 1) + "]");
  }
  if (!(options.thin_fraction >= 0.0 && options.thin_fraction <= 1.0)) {
    throw option_error("--thin", num(options.thin_fraction) + " is out of range: must be in [0, 1]");
  }
}

/// The generator kinds objects are drawn from: `options.kinds`, checked, or all.
std::vector<std::string> drawn_kinds(const GenerateOptions& options) {
  for (const std::string& k : options.kinds) {
    if (std::find(generator_kinds().begin(), generator_kinds().end(), k) == generator_kinds().end()) {
      std::string allowed;
      for (const auto& g : generator_kinds()) allowed += (allowed.empty() ? "" : ", ") + g;
      throw option_error("--kinds", "unknown kind '" + k + "' (allowed: " + allowed + ")");
    }
  }
  return options.kinds.empty() ? generator_kinds() : options.kinds;
}

/// A pile puts round kinds at the bottom (upright, random yaw): on the
/// platform's low rolling friction they roll away when they land on a side.
bool is_round(const Item& it) {
  return it.kind == "cylinder" || it.kind == "tube" || it.kind == "bottle" || it.kind == "shattered_cylinder";
}

/// The objects, drawn in order (a pile's round ones moved to the front).
std::vector<Item> draw_items(const GenerateOptions& options, Rng& rng) {
  const std::vector<std::string> kinds = drawn_kinds(options);
  std::vector<MeshFile> meshes;
  if (!options.mesh_dir.empty()) meshes = drawn_meshes(options.mesh_dir, options.mesh_names);
  std::map<fs::path, TriangleMesh> cache;
  std::vector<Item> items;
  for (int i = 0; i < options.objects; ++i) {
    const bool mesh = !meshes.empty() && rng.unit() < options.mesh_fraction;
    items.push_back(mesh ? mesh_item(meshes[rng.index(meshes.size())], options.mesh_dir, cache)
                         : make_item(kinds[rng.index(kinds.size())], options, rng));
  }
  if (options.pile) std::stable_partition(items.begin(), items.end(), is_round);
  return items;
}

/// Exactly round(fraction x N) bagged objects, chosen by a partial shuffle.
std::set<int> draw_bagged(const GenerateOptions& options, Rng& rng) {
  std::vector<int> order(static_cast<size_t>(options.objects));
  for (int i = 0; i < options.objects; ++i) order[static_cast<size_t>(i)] = i;
  const int bagged = static_cast<int>(std::lround(options.bagged_fraction * options.objects));
  for (int i = 0; i < bagged; ++i) {
    std::swap(order[static_cast<size_t>(i)],
              order[static_cast<size_t>(i) + rng.index(static_cast<size_t>(options.objects - i))]);
  }
  return std::set<int>(order.begin(), order.begin() + bagged);
}

/// An object placed apart: a random yaw and a footprint circle (radius r
/// about the footprint centre c_O, frame O) at `centre` (world x, y).
struct Footprint {
  double yaw = 0.0, r = 0.0, lo_z = 0.0;
  PlacementArea area;  ///< where both cameras see it up to its top (or kSeenHeight, if lower)
  Eigen::Vector2d c_O = Eigen::Vector2d::Zero(), centre = Eigen::Vector2d::Zero();
};

/// Tries one layout: every footprint, largest first (`by_size`), at a random
/// centre in its area clear of those placed before it by kGap.
bool try_layout(std::vector<Footprint>& apart, const std::vector<int>& by_size, Rng& rng) {
  for (std::size_t k = 0; k < by_size.size(); ++k) {
    Footprint& f = apart[static_cast<size_t>(by_size[k])];
    bool ok = false;
    for (int attempt = 0; attempt < kPlacementAttempts && !ok; ++attempt) {
      const PlacementArea& a = f.area;
      f.centre = Eigen::Vector2d(a.centre_x + rng.uniform(-a.half_x + f.r, a.half_x - f.r),
                                 rng.uniform(-a.half_y + f.r, a.half_y - f.r));
      ok = f.r < a.half_x && f.r < a.half_y;
      for (std::size_t m = 0; m < k && ok; ++m) {
        const Footprint& other = apart[static_cast<size_t>(by_size[m])];
        ok = (f.centre - other.centre).norm() >= f.r + other.r + kGap;
      }
    }
    if (!ok) return false;
  }
  return true;
}

/// Objects apart (no --pile): the whole layout drawn again (up to kLayouts
/// times) when one does not fit, since greedy placement in input order fails
/// on layouts that exist; then kLayouts more in the default rectangle.
std::vector<Footprint> place_apart(const GenerateOptions& options, const std::vector<Item>& items, Rng& rng) {
  std::vector<Footprint> apart(items.size());
  for (std::size_t i = 0; i < items.size(); ++i) {
    Footprint& f = apart[i];
    f.yaw = rng.uniform(-kPi, kPi);
    const Extent e = extent_of(hull_points(items[i]));
    f.c_O = e.centre;
    f.r = e.radius;
    f.lo_z = e.lo_z;
    const double top = std::min(e.hi_z - e.lo_z + kDropClearance, kSeenHeight);
    f.area = placement_area(options.focal_length, options.baseline, top);
  }
  std::vector<int> by_size(items.size());
  for (std::size_t i = 0; i < items.size(); ++i) by_size[i] = static_cast<int>(i);
  std::stable_sort(by_size.begin(), by_size.end(),
                   [&](int a, int b) { return apart[static_cast<size_t>(a)].r > apart[static_cast<size_t>(b)].r; });
  for (int layout = 0; layout < 2 * kLayouts; ++layout) {
    // Objects that do not fit where both cameras see them are laid out in
    // the default rectangle instead (their tops may leave one view).
    if (layout == kLayouts) {
      for (Footprint& f : apart) f.area = PlacementArea{};
    }
    if (try_layout(apart, by_size, rng)) return apart;
  }
  throw LayoutDoesNotFit("", 0, "--objects",
                         std::to_string(options.objects) + " objects do not fit apart in the " +
                             num(2 * kPlaceHalfX, 2) + " x " + num(2 * kPlaceHalfY, 2) +
                             " m the cameras see; give fewer objects or --pile");
}

/// An object's initial pose as written: position (m) and quaternion [x, y, z, w].
struct Placement {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector4d quaternion{0, 0, 0, 1};
};

/// Where a pile drops its objects: a ring of three around the centre, each in
/// its own 120-degree sector (so they do not overlap), the rest stacked above
/// the centre: they fall into the ring's pocket.
struct Pile {
  double top = 0.0;    ///< m: the pile's height so far (each object drops above it)
  double phase = 0.0;  ///< rad: the ring's angle
};

/// Object `i` of `objects` dropped on `pile`. The bottom layer and round
/// kinds stand on their stable faces (random yaw); the others fall at random
/// orientations.
Placement place_in_pile(const Item& it, int i, int objects, Pile& pile, Rng& rng) {
  Placement p;
  if (i < kPileLayer || is_round(it)) {
    const double yaw = rng.uniform(-kPi, kPi);
    p.quaternion = Eigen::Vector4d(0, 0, std::sin(yaw / 2), std::cos(yaw / 2));
  } else {
    p.quaternion = random_quaternion(rng);
  }
  const Eigen::Quaterniond q(p.quaternion[3], p.quaternion[0], p.quaternion[1], p.quaternion[2]);
  const Eigen::Matrix3d R = q.normalized().toRotationMatrix();
  std::vector<Eigen::Vector3d> rotated = hull_points(it);
  for (auto& point : rotated) point = R * point;
  const Extent e = extent_of(rotated);  // footprint centre and radius in the rotated frame
  Eigen::Vector2d xy = Eigen::Vector2d(rng.uniform(-kPileJitter, kPileJitter), rng.uniform(-kPileJitter, kPileJitter));
  double base = pile.top;
  if (i < kPileLayer && objects > 1) {
    // Bottom ring: footprint circle inside its own sector, kPileGap off its sides.
    if (i == 0) pile.phase = rng.uniform(0.0, 2 * kPi);
    const double angle = pile.phase + 2 * kPi * i / kPileLayer;
    const double reach = (e.radius + kPileGap + kPileJitter) / std::sin(kPi / kPileLayer);
    xy += reach * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    base = 0.0;
  }
  xy -= e.centre;
  p.position = Eigen::Vector3d(xy.x(), xy.y(), base + kDropClearance - e.lo_z);
  pile.top = std::max(pile.top, base + kDropClearance + e.hi_z - e.lo_z + kPileGap);
  return p;
}

/// An object placed apart at its footprint, resting kDropClearance above the platform.
Placement place_apart_object(const Footprint& f) {
  Placement p;
  p.quaternion = Eigen::Vector4d(0, 0, std::sin(f.yaw / 2), std::cos(f.yaw / 2));
  const Eigen::Matrix3d R = Eigen::AngleAxisd(f.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d c3(f.centre.x(), f.centre.y(), 0.0), cO3(f.c_O.x(), f.c_O.y(), 0.0);
  p.position = c3 - R * cO3 + Eigen::Vector3d(0, 0, kDropClearance - f.lo_z);
  return p;
}

/// Emits the `objects:` list: each item's pose, then its colour and bag
/// seed, drawn from `rng` in object order.
void emit_objects(YAML::Emitter& out, const GenerateOptions& options, const std::vector<Item>& items,
                  const std::set<int>& bagged, Rng& rng) {
  const std::vector<Footprint> apart = options.pile ? std::vector<Footprint>{} : place_apart(options, items, rng);
  Pile pile;
  out << YAML::BeginMap << YAML::Key << "objects" << YAML::Value << YAML::BeginSeq;
  for (int i = 0; i < options.objects; ++i) {
    const Item& it = items[static_cast<size_t>(i)];
    const Placement p = options.pile ? place_in_pile(it, i, options.objects, pile, rng)
                                     : place_apart_object(apart[static_cast<size_t>(i)]);
    out << YAML::BeginMap;
    out << YAML::Key << "name" << YAML::Value << it.kind + "_" + std::to_string(i);
    out << YAML::Key << "shape" << YAML::Value;
    emit_flow_map(out, it.shape);
    out << YAML::Key << "pose" << YAML::Value;
    emit_flow_map(out, {sequence("position", nums(p.position)), sequence("quaternion", nums(p.quaternion, 6))});
    out << YAML::Key << it.mass.key << YAML::Value << it.mass.values.front();
    out << YAML::Key << "friction" << YAML::Value << "0.6";
    const Eigen::Vector3d colour(rng.uniform(0.2, 0.9), rng.uniform(0.2, 0.9), rng.uniform(0.2, 0.9));
    out << YAML::Key << "texture" << YAML::Value;
    emit_flow_map(out, {sequence("colour", nums(colour, 2))});
    if (bagged.count(i)) {
      out << YAML::Key << "bag" << YAML::Value;
      emit_flow_map(out, {scalar("seed", std::to_string(rng.bits() >> 1))});
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
}

/// The file's first line: the command that generates it.
std::string header_comment(const GenerateOptions& options, bool default_rig) {
  std::string kinds_text;
  for (const auto& k : options.kinds) kinds_text += (kinds_text.empty() ? "" : ",") + k;
  std::string names_text;
  for (const auto& n : options.mesh_names) names_text += (names_text.empty() ? "" : ",") + n;
  return "Generated by graspcell generate --seed " + std::to_string(options.seed) + " --objects " +
         std::to_string(options.objects) + (options.pile ? " --pile" : "") +
         (options.bagged_fraction > 0 ? " --bagged " + num(options.bagged_fraction, 3) : "") +
         (kinds_text.empty() ? "" : " --kinds " + kinds_text) +
         (options.mesh_dir.empty() ? "" : " --mesh-dir " + options.mesh_dir.string()) +
         (names_text.empty() ? "" : " --mesh-names " + names_text) +
         (options.projector ? " --projector" : "") +
         (options.scale_min != 1.0 || options.scale_max != 1.0
              ? " --scale " + num(options.scale_min) + "," + num(options.scale_max)
              : "") +
         (options.thin_fraction > 0 ? " --thin " + num(options.thin_fraction, 3) : "") +
         (default_rig ? "" : " --focal-length " + focal_length_text(options.focal_length) + " --baseline " +
                                 num(options.baseline)) +
         ". Format: docs/formats.md.";
}

/// Emits the scene's name and seed and the fixed workcell: platform, camera
/// (the rig of `options`), sensor, projector; blank lines between sections.
std::string workcell_yaml(const GenerateOptions& options) {
  const bool default_rig =
      options.focal_length == GenerateOptions{}.focal_length && options.baseline == GenerateOptions{}.baseline;
  YAML::Emitter head;
  head << YAML::Comment(header_comment(options, default_rig)) << YAML::BeginMap;
  head << YAML::Key << "name" << YAML::Value << "generated_" + std::to_string(options.seed);
  head << YAML::Key << "seed" << YAML::Value << std::to_string(options.seed) << YAML::EndMap;
  YAML::Emitter platform;
  platform << YAML::BeginMap << YAML::Key << "platform" << YAML::Value << YAML::Flow << YAML::BeginMap;
  for (const Field& f : {sequence("size", {"0.6", "0.6"}), scalar("thickness", "0.02"), scalar("friction", "0.6")}) {
    platform << YAML::Key << f.key << YAML::Value;
    emit_value(platform, f);
  }
  platform << YAML::Key << "texture" << YAML::Value;
  emit_flow_map(platform, {sequence("colour", {"0.35", "0.35", "0.38"}), scalar("contrast", "0.7"),
                           scalar("feature_size", "0.004")});
  platform << YAML::EndMap << YAML::EndMap;
  YAML::Emitter camera;
  camera << YAML::BeginMap << YAML::Key << "camera" << YAML::Value << YAML::BeginMap;
  for (const Field& f : {scalar("width", std::to_string(generated_image_width)),
                         scalar("height", std::to_string(generated_image_height)),
                         scalar("focal_length", focal_length_text(options.focal_length)),
                         scalar("baseline", num(options.baseline)), scalar("near", "0.05"), scalar("far", "3.0")}) {
    camera << YAML::Key << f.key << YAML::Value << f.values.front();
  }
  camera << YAML::Key << "pose" << YAML::Value;
  emit_flow_map(camera, {sequence("position", {"0", "0", num(kCameraHeight)}), sequence("quaternion", {"1", "0", "0", "0"})});
  camera << YAML::EndMap << YAML::EndMap;
  const DisparityRange disparities = generated_disparity_range(options.focal_length, options.baseline);
  YAML::Emitter sensor;
  sensor << YAML::BeginMap << YAML::Key << "sensor" << YAML::Value;
  emit_flow_map(sensor, {scalar("num_disparities", std::to_string(disparities.num_disparities)),
                         scalar("min_disparity", std::to_string(disparities.min_disparity)),
                         scalar("noise_stddev", "2")});
  sensor << YAML::EndMap;
  std::string y = std::string(head.c_str()) + "\n\n" + platform.c_str() + "\n\n" + camera.c_str() + "\n\n" +
                  sensor.c_str() + "\n\n";
  if (options.projector) {
    YAML::Emitter projector;
    projector << YAML::BeginMap << YAML::Key << "projector" << YAML::Value << YAML::Flow << YAML::BeginMap
              << YAML::EndMap << YAML::EndMap;
    y += std::string(projector.c_str()) + "\n\n";
  }
  return y;
}

/// The `grippers:` list: `options.grippers`, or the default set, absolute.
std::string grippers_yaml(const GenerateOptions& options) {
  std::vector<fs::path> grippers = options.grippers;
  if (grippers.empty()) {
    for (const char* g : {"two_one_flat.yaml", "two_one_grooved.yaml", "two_one_padded.yaml"})
      grippers.push_back(data_dir() / "grippers" / g);
  }
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "grippers" << YAML::Value << YAML::BeginSeq;
  for (const auto& g : grippers) out << YAML::DoubleQuoted << fs::absolute(g).lexically_normal().string();
  out << YAML::EndSeq << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace

DisparityRange generated_disparity_range(double focal_length, double baseline) {
  const double fb = focal_length * baseline;
  // The tolerance keeps exact multiples (f B / 0.45 = 80 for the default
  // rig) from rounding up a whole step.
  const double lo = std::floor(fb / (kFarthestSeen * kCameraHeight) / 16.0 + 1e-9);
  const double hi = std::ceil(fb / (kCameraHeight - kNearestSeen) / 16.0 - 1e-9);
  DisparityRange r;
  r.min_disparity = 16 * static_cast<int>(lo);
  r.num_disparities = 16 * std::max(1, static_cast<int>(hi - lo));
  return r;
}

std::optional<RigProblem> generated_rig_problem(double focal_length, double baseline) {
  const std::string rig =
      "focal length " + focal_length_text(focal_length) + " px and baseline " + num(baseline) + " m";
  const DisparityRange disparities = generated_disparity_range(focal_length, baseline);
  if (disparities.min_disparity + disparities.num_disparities >= generated_image_width) {
    return RigProblem{true, "the disparity range " + std::to_string(disparities.min_disparity) + " + " +
                                std::to_string(disparities.num_disparities) + " px of " + rig + " does not fit the " +
                                std::to_string(generated_image_width) + " px wide image"};
  }
  const PlacementArea area = placement_area(focal_length, baseline);
  if (area.half_x < kMinPlaceHalf || area.half_y < kMinPlaceHalf) {
    return RigProblem{false, "both cameras of " + rig + " see only " + num(2 * std::max(area.half_x, 0.0), 3) +
                                 " x " + num(2 * area.half_y, 3) + " m of the platform " + num(kSeenHeight, 2) +
                                 " m above it (at least " + num(2 * kMinPlaceHalf, 2) + " x " +
                                 num(2 * kMinPlaceHalf, 2) + " needed)"};
  }
  return std::nullopt;
}

std::vector<std::string> mesh_names_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const MeshFile& m : list_meshes(dir)) names.push_back(mesh_name(m.path, dir));
  return names;
}

std::string generate_scene_yaml(const GenerateOptions& options) {
  check_options(options);
  Rng rng(options.seed);
  const std::vector<Item> items = draw_items(options, rng);
  const std::set<int> bagged = draw_bagged(options, rng);
  YAML::Emitter objects;
  emit_objects(objects, options, items, bagged, rng);
  return workcell_yaml(options) + objects.c_str() + "\n\n" + grippers_yaml(options);
}

}  // namespace graspcell
