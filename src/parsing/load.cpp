#include "core/errors.hpp"
#include "parsing/load.hpp"
#include "shapes/mesh.hpp"

#include <cmath>
#include <map>
#include <optional>
#include <stdexcept>
#include <utility>

#include "core/numbers.hpp"
#include "core/seeds.hpp"
#include "parsing/yaml_reader.hpp"
#include "shapes/bag.hpp"
#include "shapes/convex.hpp"
#include "shapes/generators.hpp"

namespace graspcell {

namespace {

using detail::fmt;
using yaml::Range;
using yaml::Reader;

/// Default texture seed of body `stream` (platform 0, object i 1 + i,
/// obstacle j 1 + Limits::max_objects + j) of a scene with seed `scene_seed`.
std::uint64_t texture_seed(std::uint64_t scene_seed, std::uint64_t stream) {
  return splitmix64(scene_seed ^ splitmix64(stream));
}

std::string vec_text(const Eigen::VectorXd& v) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + fmt(v[i]);
  return s + "]";
}

Eigen::Vector3d vec3(const Reader& r, const std::string& key, const Range& range) {
  return r.at(key).as_vector(3, range);
}

/// Rejects `r` unless exactly one of the keys `a` and `b` is given.
void require_one_of(const Reader& r, const std::string& a, const std::string& b) {
  const bool has_a = r.find(a).has_value();
  const bool has_b = r.find(b).has_value();
  if (has_a && has_b) r.fail_at(b, "give exactly one of " + a + " or " + b + ", not both");
  if (!has_a && !has_b) r.fail("missing " + a + " or " + b + " (give exactly one)");
}

/// `relative` (a path written in a file) resolved from `folder`, absolute and normal.
std::filesystem::path resolve(const std::filesystem::path& folder, const std::string& relative) {
  return std::filesystem::absolute(folder / relative).lexically_normal();
}

TextureSpec read_texture(const std::optional<Reader>& r, std::uint64_t default_seed) {
  TextureSpec t;
  t.seed = default_seed;
  if (!r) return t;
  r->keys({"colour", "contrast", "feature_size", "seed"});
  if (const auto c = r->find("colour")) t.colour = c->as_vector(3, Range::closed(0.0, 1.0));
  t.contrast = r->number("contrast", t.contrast, Range::closed(0.0, 1.0));
  t.feature_size = r->number("feature_size", t.feature_size, Range::positive(1.0));
  if (const auto s = r->find("seed")) t.seed = s->as_uint64();
  return t;
}

/// `{position: [x,y,z], quaternion: [x,y,z,w] | rpy: [r,p,y]}`; no orientation
/// is the identity.
Eigen::Isometry3d read_pose(const Reader& r) {
  r.keys({"position", "quaternion", "rpy"});
  const Eigen::Vector3d p = vec3(r, "position", Range::any());
  if (r.has("quaternion") && r.has("rpy")) {
    r.fail_at("rpy", "give either quaternion or rpy, not both");
  }
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = p;
  if (const auto q = r.find("quaternion")) {
    const Eigen::Vector4d xyzw = q->as_vector(4, Range::any());
    if (xyzw.norm() < 1e-9) {
      q->fail("quaternion " + vec_text(xyzw) + " has zero norm; give [x, y, z, w], e.g. [0, 0, 0, 1] for identity");
    }
    X = make_pose(p, xyzw / xyzw.norm());
  } else if (const auto rpy = r.find("rpy")) {
    const Eigen::Vector3d a = rpy->as_vector(3, Range::any());
    X.linear() = rotation_from_rpy(a[0], a[1], a[2]);
  }
  return X;
}

/// A generator's parameters as a shape, failing at `r` on its message.
template <typename Make>
ShapeSpec generated(const Reader& r, const Make& make) {
  try {
    return make();
  } catch (const std::invalid_argument& e) {
    r.fail(e.what());
  }
  return {};
}

/// `type: mesh`: the mesh file (assimp) and its convex pieces, from the
/// `collision` file's parts or by decomposition.
ShapeSpec read_mesh_shape(const Reader& r) {
  r.keys({"type", "file", "scale", "collision"});
  ShapeSpec s;
  s.kind = ShapeKind::Mesh;
  const Reader file_node = r.at("file");
  s.mesh_path = resolve(r.folder(), file_node.as_string());
  s.mesh_scale = r.number("scale", 1.0, Range::positive());
  try {
    s.mesh = load_mesh(s.mesh_path, s.mesh_scale);
  } catch (const InputError& e) {
    file_node.fail("mesh " + s.mesh_path.string() + ": " + e.message());
  }
  if (const auto collision = r.find("collision")) {
    const std::filesystem::path path = resolve(r.folder(), collision->as_string());
    try {
      s.pieces = pieces_from_components(load_mesh(path, s.mesh_scale));
    } catch (const InputError& e) {
      collision->fail("mesh " + path.string() + ": " + e.message());
    }
    if (s.pieces.empty()) collision->fail("mesh " + path.string() + " has no part that spans a volume");
  } else {
    try {
      s.pieces = decompose_mesh(s.mesh);
    } catch (const std::invalid_argument&) {
      s.pieces.clear();  // a flat mesh: physics reports it if it is used
    }
  }
  return s;
}

/// One of the procedural generators' `type`s and its parameters, or none if
/// `type` names no generator.
std::optional<ShapeSpec> read_generated_shape(const Reader& r, const std::string& type) {
  if (type == "shattered_cylinder") {
    r.keys({"type", "radius", "height", "wall", "wedges", "break_depth", "seed"});
    ShatteredCylinderParams p;
    p.radius = r.number("radius", Range::positive(0.5));
    p.height = r.number("height", Range::positive(1.0));
    p.wall = r.number("wall", p.wall, Range::non_negative(0.5));
    p.wedges = r.integer("wedges", p.wedges, 3, 64);
    p.break_depth = r.number("break_depth", p.break_depth, Range::closed(0.0, 0.9));
    if (const auto seed = r.find("seed")) p.seed = seed->as_uint64();
    return generated(r, [&] { return make_shattered_cylinder(p); });
  }
  if (type == "blob") {
    r.keys({"type", "size", "roughness", "points", "seed"});
    BlobParams p;
    p.size = vec3(r, "size", Range::positive(1.0));
    p.roughness = r.number("roughness", p.roughness, Range::closed(0.0, 0.5));
    p.points = r.integer("points", p.points, 8, 2000);
    if (const auto seed = r.find("seed")) p.seed = seed->as_uint64();
    return generated(r, [&] { return make_blob(p); });
  }
  if (type == "l_bracket") {
    r.keys({"type", "size", "thickness"});
    LBracketParams p;
    p.size = vec3(r, "size", Range::positive(1.0));
    p.thickness = r.number("thickness", p.thickness, Range::positive(1.0));
    return generated(r, [&] { return make_l_bracket(p); });
  }
  if (type == "tube") {
    r.keys({"type", "radius", "height", "wall", "segments"});
    TubeParams p;
    p.radius = r.number("radius", Range::positive(0.5));
    p.height = r.number("height", Range::positive(1.0));
    p.wall = r.number("wall", p.wall, Range::positive(0.5));
    p.segments = r.integer("segments", p.segments, 3, 256);
    return generated(r, [&] { return make_tube(p); });
  }
  if (type == "bottle") {
    r.keys({"type", "radius", "height", "neck_radius", "neck_height", "shoulder_height", "segments"});
    BottleParams p;
    p.radius = r.number("radius", Range::positive(0.5));
    p.height = r.number("height", Range::positive(1.0));
    p.neck_radius = r.number("neck_radius", 0.4 * p.radius, Range::positive(0.5));
    p.neck_height = r.number("neck_height", 0.2 * p.height, Range::positive(1.0));
    p.shoulder_height = r.number("shoulder_height", 0.2 * p.height, Range::positive(1.0));
    p.segments = r.integer("segments", p.segments, 3, 256);
    return generated(r, [&] { return make_bottle(p); });
  }
  return std::nullopt;
}

/// `type: box | cylinder | mesh | <generator>` and its dimensions; mesh and
/// collision paths resolve relative to the file being read. Objects only
/// (`allow_mesh`) may be meshes or generated shapes.
ShapeSpec read_shape(const Reader& r, bool allow_mesh) {
  r.keys({"type", "size", "radius", "height", "file", "scale", "collision", "wall", "wedges", "break_depth",
          "seed", "roughness", "points", "thickness", "segments", "neck_radius", "neck_height",
          "shoulder_height"});  // typos first, then per type
  const Reader type_node = r.at("type");
  const std::string type = type_node.as_string();
  ShapeSpec s;
  if (type == "box") {
    r.keys({"type", "size"});
    s.kind = ShapeKind::Box;
    s.size = vec3(r, "size", Range::positive(Limits::max_extent));
  } else if (type == "cylinder") {
    r.keys({"type", "radius", "height"});
    s.kind = ShapeKind::Cylinder;
    s.radius = r.number("radius", Range::positive(Limits::max_extent / 2));
    s.height = r.number("height", Range::positive(Limits::max_extent));
  } else if (type == "mesh" && allow_mesh) {
    s = read_mesh_shape(r);
  } else if (auto generated_shape = allow_mesh ? read_generated_shape(r, type) : std::nullopt) {
    s = std::move(*generated_shape);
  } else {
    type_node.fail("unknown shape type '" + type + "' (allowed: " +
                   (allow_mesh ? "box, cylinder, mesh, shattered_cylinder, blob, l_bracket, tube, bottle"
                               : "box, cylinder") +
                   ")");
  }
  s.generator = type;
  return s;
}

/// `bag: {clearance, wrinkle, mass, friction, seed}` (all optional), its
/// shell and pieces built around `item`. Default seed: stream
/// 1 + max_objects + max_obstacles + index.
BagSpec read_bag(const Reader& r, const ShapeSpec& item, int index, std::uint64_t scene_seed) {
  r.require_mapping();
  r.keys({"clearance", "wrinkle", "mass", "friction", "seed"});
  BagSpec b;
  b.seed = texture_seed(scene_seed, 1 + Limits::max_objects + Limits::max_obstacles + static_cast<std::uint64_t>(index));
  b.clearance = r.number("clearance", b.clearance, Range::non_negative(0.1));
  b.wrinkle = r.number("wrinkle", b.wrinkle, Range::non_negative(0.1));
  if (b.wrinkle > b.clearance) {
    r.fail_at(r.has("wrinkle") ? "wrinkle" : "clearance",
              "wrinkle (" + fmt(b.wrinkle) + ") must be <= clearance (" + fmt(b.clearance) +
                  "): deeper folds would cut into the item");
  }
  b.mass = r.number("mass", b.mass, Range::positive(10.0));
  b.friction = r.number("friction", b.friction, Range::non_negative());
  if (const auto s = r.find("seed")) b.seed = s->as_uint64();
  try {
    build_bag(item, b);
  } catch (const std::invalid_argument& e) {
    r.fail(std::string("cannot wrap the shape: ") + e.what());
  }
  return b;
}

ObjectSpec read_object(const Reader& r, int index, std::uint64_t scene_seed) {
  r.keys({"name", "shape", "pose", "mass", "density", "friction", "texture", "bag"});
  ObjectSpec o;
  o.name = r.string("name", "object" + std::to_string(index));
  o.shape = read_shape(r.at("shape"), true);
  o.X_WO = read_pose(r.mapping("pose"));
  require_one_of(r, "mass", "density");
  const auto mass = r.find("mass");
  const auto density = r.find("density");
  if (mass) {
    o.mass = mass->as_number(Range::positive());
  } else {
    const double rho = density->as_number(Range::positive());
    if (o.shape.kind == ShapeKind::Mesh) {
      const long open = mesh_open_edges(o.shape.mesh);
      if (open > 0) {
        density->fail("the mesh is open or non-manifold (" + std::to_string(open) +
                      " edges not shared by exactly 2 triangles), so its volume is undefined; give mass instead");
      }
    }
    const double volume = shape_volume(o.shape);
    o.mass = rho * volume;
    if (!(o.mass > 0.0) || !std::isfinite(o.mass)) {
      density->fail("density " + fmt(rho) + " kg/m^3 x volume " + fmt(volume) + " m^3 gives mass " +
                    fmt(o.mass) + " kg; must be > 0");
    }
  }
  o.friction = r.number("friction", o.friction, Range::non_negative());
  o.texture = read_texture(r.find("texture"), texture_seed(scene_seed, 1 + static_cast<std::uint64_t>(index)));
  if (const auto bag = r.find("bag")) o.bag = read_bag(*bag, o.shape, index, scene_seed);
  return o;
}

ObstacleSpec read_obstacle(const Reader& r, int index, std::uint64_t scene_seed) {
  r.keys({"name", "shape", "pose", "friction", "texture"});
  ObstacleSpec o;
  o.name = r.string("name", "obstacle" + std::to_string(index));
  o.shape = read_shape(r.at("shape"), false);
  o.X_WO = read_pose(r.mapping("pose"));
  o.friction = r.number("friction", o.friction, Range::non_negative());
  o.texture = read_texture(r.find("texture"),
                           texture_seed(scene_seed, 1 + Limits::max_objects + static_cast<std::uint64_t>(index)));
  return o;
}

Platform read_platform(const Reader& r, std::uint64_t scene_seed) {
  r.keys({"size", "thickness", "friction", "texture"});
  Platform p;
  p.size = r.at("size").as_vector(2, Range::positive(Limits::max_extent));
  p.thickness = r.number("thickness", p.thickness, Range::positive(Limits::max_extent));
  p.friction = r.number("friction", p.friction, Range::non_negative());
  p.texture = read_texture(r.find("texture"), texture_seed(scene_seed, 0));
  return p;
}

/// OpenCV-frame camera pose looking from `eye` at `target`: z_C toward the
/// target, y_C (image down) opposite to `up` projected normal to z_C, x_C =
/// y_C × z_C (image right). With the default up (+z_W) and a view along ±z_W,
/// +y_W is used as up instead.
Eigen::Isometry3d read_look_at(const Reader& r) {
  r.keys({"eye", "target", "up"});
  const Eigen::Vector3d eye = vec3(r, "eye", Range::any());
  const Eigen::Vector3d target = vec3(r, "target", Range::any());
  const Eigen::Vector3d view = target - eye;
  if (view.norm() < 1e-9) r.fail_at("target", "target " + vec_text(target) + " coincides with eye");
  const Eigen::Vector3d z = view.normalized();
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  if (const auto u = r.find("up")) {
    up = u->as_vector(3, Range::any());
    if (up.cross(z).norm() < 1e-9 * std::max(1.0, up.norm())) {
      u->fail("up " + vec_text(up) + " is zero or parallel to the viewing direction");
    }
  } else if (up.cross(z).norm() < 1e-9) {
    up = Eigen::Vector3d::UnitY();
  }
  const Eigen::Vector3d y = -(up - up.dot(z) * z).normalized();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().col(0) = y.cross(z);
  X.linear().col(1) = y;
  X.linear().col(2) = z;
  X.translation() = eye;
  return X;
}

CameraRig read_camera(const Reader& r, const Platform& platform) {
  r.keys({"width", "height", "focal_length", "fov_deg", "principal_point", "baseline", "near", "far", "pose",
          "look_at"});
  CameraRig c;
  c.width = static_cast<int>(r.at("width").as_integer(1, Limits::max_image_pixels));
  c.height = static_cast<int>(r.at("height").as_integer(1, Limits::max_image_pixels));
  const long long pixels = static_cast<long long>(c.width) * c.height;
  if (pixels > Limits::max_image_pixels) {
    r.fail_at("height", "image " + std::to_string(c.width) + " x " + std::to_string(c.height) + " = " +
                            std::to_string(pixels) + " px exceeds the limit of " +
                            std::to_string(Limits::max_image_pixels) + " px");
  }
  require_one_of(r, "focal_length", "fov_deg");
  const auto focal = r.find("focal_length");
  const auto fov = r.find("fov_deg");
  if (focal) {
    c.fx = focal->as_number(Range::positive());
  } else {
    const double fov_rad = fov->as_number(Range::open(0.0, 180.0)) * EIGEN_PI / 180.0;
    c.fx = (c.width / 2.0) / std::tan(fov_rad / 2.0);
  }
  c.fy = c.fx;
  c.cx = (c.width - 1) / 2.0;
  c.cy = (c.height - 1) / 2.0;
  if (const auto pp = r.find("principal_point")) {
    const Eigen::VectorXd v = pp->as_vector(2, Range::any());
    if (v[0] < 0.0 || v[0] > c.width - 1 || v[1] < 0.0 || v[1] > c.height - 1) {
      pp->fail("principal point " + vec_text(v) + " is outside the image [0, " + std::to_string(c.width - 1) +
               "] x [0, " + std::to_string(c.height - 1) + "]");
    }
    c.cx = v[0];
    c.cy = v[1];
  }
  c.baseline = r.number("baseline", Range::positive(Limits::max_extent));
  c.near = r.number("near", c.near, Range::positive());
  c.far = r.number("far", c.far, Range::positive());
  if (c.far <= c.near) r.fail_at("far", "far (" + fmt(c.far) + ") must be > near (" + fmt(c.near) + ")");

  const auto pose = r.find("pose");
  const auto look_at = r.find("look_at");
  if (pose && look_at) r.fail_at("look_at", "give exactly one of pose or look_at, not both");
  if (!pose && !look_at) r.fail("missing pose or look_at (give exactly one)");
  if (pose) {
    pose->require_mapping();
    c.X_WL = read_pose(*pose);
  } else {
    look_at->require_mapping();
    c.X_WL = read_look_at(*look_at);
  }

  // The optical axis must hit the platform's top rectangle from above.
  const Reader& where = pose ? *pose : *look_at;
  const Eigen::Vector3d o = c.X_WL.translation();
  const Eigen::Vector3d d = c.X_WL.linear().col(2);
  const std::string rect = fmt(platform.size.x()) + " x " + fmt(platform.size.y()) + " m at z = 0";
  if (o.z() <= 0.0 || d.z() >= -1e-12) {
    where.fail("the camera does not see the platform: its optical axis " + vec_text(d) + " from " + vec_text(o) +
               " must point down onto the platform top (" + rect + ")");
  }
  const Eigen::Vector3d hit = o + (-o.z() / d.z()) * d;
  if (std::abs(hit.x()) > platform.size.x() / 2 || std::abs(hit.y()) > platform.size.y() / 2) {
    where.fail("the camera does not see the platform: its optical axis hits z = 0 at " +
               vec_text(hit.head<2>()) + ", outside the platform top (" + rect + ")");
  }
  return c;
}

/// `projector: {offset, dot_pitch, density, power, seed}`; every key optional.
Projector read_projector(const Reader& r, std::uint64_t scene_seed) {
  r.keys({"offset", "dot_pitch", "density", "power", "seed"});
  Projector p;
  if (const auto o = r.find("offset")) p.offset = o->as_vector(3, Range::closed(-Limits::max_extent, Limits::max_extent));
  p.dot_pitch = r.number("dot_pitch", p.dot_pitch, Range::positive(0.1));
  p.density = r.number("density", p.density, Range::open(0.0, 1.0));
  p.power = r.number("power", p.power, Range::closed(0.0, 10.0));
  p.seed = texture_seed(scene_seed, 1 + 2 * Limits::max_objects + Limits::max_obstacles);
  if (const auto s = r.find("seed")) p.seed = s->as_uint64();
  return p;
}

SensorParams read_sensor(const std::optional<Reader>& r, const CameraRig& rig) {
  SensorParams s;
  if (!r) return s;
  r->keys({"noise_stddev", "num_disparities", "min_disparity", "block_size", "p1_per_channel", "p2_per_channel",
           "uniqueness", "speckle_window", "speckle_range", "disp12_max_diff", "pre_filter_cap", "subpixel_window",
           "max_hole_fill", "edge_trim", "workspace_height", "workspace_below", "detail_height", "detail_margin"});
  s.noise_stddev = r->number("noise_stddev", s.noise_stddev, Range::closed(0.0, 255.0));
  if (const auto n = r->find("num_disparities")) {
    const long long v = n->as_integer(-(1LL << 31), 1LL << 31);
    if (v <= 0 || v % 16 != 0 || v > 4096) {
      n->fail(std::to_string(v) + " must be a positive multiple of 16 (at most 4096)");
    }
    s.num_disparities = static_cast<int>(v);
  }
  s.min_disparity = r->integer("min_disparity", s.min_disparity, -4096, 4096);
  if (const auto b = r->find("block_size")) {
    const long long v = b->as_integer(1, 11);
    if (v % 2 == 0) b->fail(std::to_string(v) + " must be odd (1, 3, ..., 11)");
    s.block_size = static_cast<int>(v);
  }
  s.p1_per_channel = r->integer("p1_per_channel", s.p1_per_channel, 0, 100000);
  s.p2_per_channel = r->integer("p2_per_channel", s.p2_per_channel, 0, 100000);
  if (s.p2_per_channel <= s.p1_per_channel) {
    r->fail_at(r->has("p2_per_channel") ? "p2_per_channel" : "p1_per_channel",
               "P2 must be > P1: p2_per_channel (" + std::to_string(s.p2_per_channel) + ") must be > p1_per_channel (" +
                   std::to_string(s.p1_per_channel) + ")");
  }
  s.uniqueness = r->integer("uniqueness", s.uniqueness, 0, 100);
  s.speckle_window = r->integer("speckle_window", s.speckle_window, 0, 100000);
  s.speckle_range = r->integer("speckle_range", s.speckle_range, 0, 100000);
  s.disp12_max_diff = r->integer("disp12_max_diff", s.disp12_max_diff, -100000, 100000);
  s.pre_filter_cap = r->integer("pre_filter_cap", s.pre_filter_cap, 1, 63);
  s.workspace_height = r->number("workspace_height", s.workspace_height, Range::closed(0.0, 10.0));
  s.workspace_below = r->number("workspace_below", s.workspace_below, Range::closed(0.0, 10.0));
  s.detail_height = r->number("detail_height", s.detail_height, Range::closed(0.0, 1.0));
  s.detail_margin = r->integer("detail_margin", s.detail_margin, 0, 1000);
  if (const auto w = r->find("subpixel_window")) {
    const long long v = w->as_integer(0, 31);
    if (v != 0 && v % 2 == 0) w->fail(std::to_string(v) + " must be 0 (off) or odd (1, 3, ..., 31)");
    s.subpixel_window = static_cast<int>(v);
  }
  s.max_hole_fill = r->integer("max_hole_fill", s.max_hole_fill, 0, 1000);
  s.edge_trim = r->integer("edge_trim", s.edge_trim, 0, 16);
  if (s.min_disparity + s.num_disparities >= rig.width) {
    r->fail_at("num_disparities", "min_disparity + num_disparities (" +
                                      std::to_string(s.min_disparity + s.num_disparities) +
                                      ") must be < camera.width (" + std::to_string(rig.width) + ")");
  }
  return s;
}

ModelParams read_model(const std::optional<Reader>& r) {
  ModelParams m;
  if (!r) return m;
  r->keys({"cell_size", "platform_tolerance", "discontinuity", "layer_height", "polygon_tolerance", "min_object_area",
           "workspace_margin", "plane_search_band", "ransac_iterations", "max_platform_tilt", "layer_merge_tolerance",
           "colour_band", "colour_refit", "unseen_space"});
  m.cell_size = r->number("cell_size", m.cell_size, Range::positive(1.0));
  m.platform_tolerance = r->number("platform_tolerance", m.platform_tolerance, Range::positive(1.0));
  m.discontinuity = r->number("discontinuity", m.discontinuity, Range::positive(1.0));
  m.layer_height = r->number("layer_height", m.layer_height, Range::positive(1.0));
  m.polygon_tolerance = r->number("polygon_tolerance", m.polygon_tolerance, Range::non_negative(1.0));
  m.min_object_area = r->number("min_object_area", m.min_object_area, Range::non_negative());
  m.workspace_margin = r->number("workspace_margin", m.workspace_margin, Range::non_negative(Limits::max_extent));
  m.plane_search_band = r->number("plane_search_band", m.plane_search_band, Range::positive(1.0));
  m.ransac_iterations = r->integer("ransac_iterations", m.ransac_iterations, 1, 1000000);
  m.max_platform_tilt = r->number("max_platform_tilt", m.max_platform_tilt, Range::positive(EIGEN_PI / 2));
  m.layer_merge_tolerance = r->number("layer_merge_tolerance", m.layer_merge_tolerance, Range::non_negative(1.0));
  m.colour_band = r->integer("colour_band", m.colour_band, 0, 16);
  m.colour_refit = r->boolean("colour_refit", m.colour_refit);
  m.unseen_space = r->boolean("unseen_space", m.unseen_space);
  return m;
}

/// The items of an optional list, at most `limit`.
std::vector<Reader> read_list(const Reader& root, const std::string& key, int limit, const std::string& what) {
  const auto list = root.find(key);
  if (!list) return {};
  const std::vector<Reader> items = list->as_list();
  if (static_cast<long>(items.size()) > limit) {
    list->fail(std::to_string(items.size()) + " " + what + " exceed the limit of " + std::to_string(limit));
  }
  return items;
}

}  // namespace

Scene load_scene(const std::filesystem::path& file) { return load_scene(file, file.parent_path()); }

Scene load_scene(const std::filesystem::path& file, const std::filesystem::path& folder) {
  const Reader root = Reader::open(file, folder);
  root.keys({"name", "seed", "platform", "camera", "sensor", "projector", "model", "objects", "obstacles", "grippers"});
  Scene scene;
  scene.source = file;
  scene.name = root.string("name", file.stem().string());
  if (const auto seed = root.find("seed")) scene.seed = seed->as_uint64();
  scene.platform = read_platform(root.mapping("platform"), scene.seed);
  scene.rig = read_camera(root.mapping("camera"), scene.platform);
  scene.sensor = read_sensor(root.find("sensor"), scene.rig);
  if (const auto projector = root.find("projector")) scene.projector = read_projector(*projector, scene.seed);
  scene.model = read_model(root.find("model"));

  std::map<std::string, std::string> names;  // name -> key path of its first use
  auto claim = [&](const Reader& item, const std::string& name) {
    const auto [it, inserted] = names.emplace(name, item.path());
    if (!inserted) item.fail_at("name", "duplicate name '" + name + "' (also " + it->second + ")");
  };
  const auto objects = read_list(root, "objects", Limits::max_objects, "objects");
  for (size_t i = 0; i < objects.size(); ++i) {
    scene.objects.push_back(read_object(objects[i], static_cast<int>(i), scene.seed));
    claim(objects[i], scene.objects.back().name);
  }
  const auto obstacles = read_list(root, "obstacles", Limits::max_obstacles, "obstacles");
  for (size_t i = 0; i < obstacles.size(); ++i) {
    scene.obstacles.push_back(read_obstacle(obstacles[i], static_cast<int>(i), scene.seed));
    claim(obstacles[i], scene.obstacles.back().name);
  }
  if (const auto grippers = root.find("grippers")) {
    for (const Reader& item : grippers->as_list()) {
      const std::filesystem::path path = resolve(item.folder(), item.as_string());
      std::error_code ec;
      if (!std::filesystem::is_regular_file(path, ec)) item.fail("gripper file not found: " + path.string());
      load_gripper(path);  // validate now: a bad gripper file is reported with its own file and line
      scene.grippers.push_back(path);
    }
  }
  return scene;
}

GripperSpec load_gripper(const std::filesystem::path& file) {
  const Reader r = Reader::open(file);
  r.keys({"name", "interface", "finger", "opening", "finger_force", "friction", "finger_mass", "palm_size"});
  GripperSpec g;
  g.name = r.string("name", file.stem().string());
  if (const auto i = r.find("interface")) {
    const std::string s = i->as_string();
    if (s == "flat") {
      g.interface = FingerInterface::Flat;
    } else if (s == "grooved") {
      g.interface = FingerInterface::Grooved;
    } else if (s == "padded") {
      g.interface = FingerInterface::Padded;
    } else {
      i->fail("unknown interface '" + s + "' (allowed: flat, grooved, padded)");
    }
  }
  const Range extent = Range::positive(Limits::max_extent);
  const Reader finger = r.mapping("finger");
  finger.keys({"width", "thickness", "length", "spacing"});
  g.finger_width = finger.number("width", extent);
  g.finger_thickness = finger.number("thickness", extent);
  g.finger_length = finger.number("length", extent);
  g.finger_spacing = finger.number("spacing", extent);
  if (g.finger_spacing <= 2 * g.finger_width) {
    finger.fail_at("spacing", "fingers cannot interlace when closed: spacing (" + fmt(g.finger_spacing) +
                                  ") must be > 2 x width (" + fmt(2 * g.finger_width) + ")");
  }
  const Reader opening = r.mapping("opening");
  opening.keys({"min", "max"});
  g.opening_min = opening.number("min", Range::non_negative(Limits::max_extent));
  g.opening_max = opening.number("max", extent);
  if (g.opening_min >= g.opening_max) {
    opening.fail_at("min", "opening min (" + fmt(g.opening_min) + ") must be < max (" + fmt(g.opening_max) + ")");
  }
  g.finger_force = r.number("finger_force", Range::positive(1e4));
  g.friction = r.number("friction", Range::non_negative());
  g.finger_mass = r.number("finger_mass", Range::positive(100.0));
  g.palm_size = vec3(r, "palm_size", extent);
  const double need_x = g.finger_spacing + g.finger_width;
  const double need_y = g.opening_max + 2 * g.finger_thickness;
  if (g.palm_size.x() < need_x || g.palm_size.y() < need_y) {
    r.fail_at("palm_size", "palm " + fmt(g.palm_size.x()) + " x " + fmt(g.palm_size.y()) +
                               " m is too small to carry the fingers at opening max: needs at least " + fmt(need_x) +
                               " (spacing + width) x " + fmt(need_y) + " (opening max + 2 x thickness)");
  }
  return g;
}

namespace {

std::pair<CriteriaWeights, PlanParams> read_weights_file(const std::filesystem::path& file) {
  const Reader r = Reader::open(file);
  r.keys({"weights", "clearance_min", "clearance_max", "centroid_distance_scale", "height_scale",
          "angle_stddev_scale", "clearance_deviation_scale", "surface_contact_scale", "contact_tolerance",
          "min_score", "friction_alignment_scale", "gravity_torque_scale", "wrench_quality_scale",
          "contact_area_scale", "grasp_depth_scale", "grooved_angle_stddev_factor",
          "padded_clearance_deviation_factor", "plan"});
  CriteriaWeights c;
  if (const auto w = r.find("weights")) {
    w->keys({"clearance", "centroid_distance", "height", "angle_stddev", "clearance_deviation", "surface_contact",
             "friction_alignment", "gravity_torque", "wrench_quality", "contact_area", "grasp_depth"});
    CriterionWeights& k = c.weights;
    k.clearance = w->number("clearance", k.clearance, Range::non_negative());
    k.centroid_distance = w->number("centroid_distance", k.centroid_distance, Range::non_negative());
    k.height = w->number("height", k.height, Range::non_negative());
    k.angle_stddev = w->number("angle_stddev", k.angle_stddev, Range::non_negative());
    k.clearance_deviation = w->number("clearance_deviation", k.clearance_deviation, Range::non_negative());
    k.surface_contact = w->number("surface_contact", k.surface_contact, Range::non_negative());
    k.friction_alignment = w->number("friction_alignment", k.friction_alignment, Range::non_negative());
    k.gravity_torque = w->number("gravity_torque", k.gravity_torque, Range::non_negative());
    k.wrench_quality = w->number("wrench_quality", k.wrench_quality, Range::non_negative());
    k.contact_area = w->number("contact_area", k.contact_area, Range::non_negative());
    k.grasp_depth = w->number("grasp_depth", k.grasp_depth, Range::non_negative());
    const double sum = k.clearance + k.centroid_distance + k.height + k.angle_stddev + k.clearance_deviation +
                       k.surface_contact + k.friction_alignment + k.gravity_torque + k.wrench_quality +
                       k.contact_area + k.grasp_depth;
    if (!(sum > 0.0)) w->fail("the sum of weights must be > 0 (all weights are 0)");
  }
  c.clearance_min = r.number("clearance_min", c.clearance_min, Range::non_negative(1.0));
  c.clearance_max = r.number("clearance_max", c.clearance_max, Range::positive(1.0));
  if (c.clearance_min >= c.clearance_max) {
    r.fail_at(r.has("clearance_min") ? "clearance_min" : "clearance_max",
              "clearance_min (" + fmt(c.clearance_min) + ") must be < clearance_max (" + fmt(c.clearance_max) + ")");
  }
  c.centroid_distance_scale = r.number("centroid_distance_scale", c.centroid_distance_scale, Range::positive());
  c.height_scale = r.number("height_scale", c.height_scale, Range::positive());
  c.angle_stddev_scale = r.number("angle_stddev_scale", c.angle_stddev_scale, Range::positive());
  c.clearance_deviation_scale = r.number("clearance_deviation_scale", c.clearance_deviation_scale, Range::positive());
  c.surface_contact_scale = r.number("surface_contact_scale", c.surface_contact_scale, Range::positive());
  c.contact_tolerance = r.number("contact_tolerance", c.contact_tolerance, Range::non_negative(1.0));
  c.min_score = r.number("min_score", c.min_score, Range::any());
  c.friction_alignment_scale = r.number("friction_alignment_scale", c.friction_alignment_scale, Range::positive());
  c.gravity_torque_scale = r.number("gravity_torque_scale", c.gravity_torque_scale, Range::positive());
  c.wrench_quality_scale = r.number("wrench_quality_scale", c.wrench_quality_scale, Range::positive());
  c.contact_area_scale = r.number("contact_area_scale", c.contact_area_scale, Range::positive());
  c.grasp_depth_scale = r.number("grasp_depth_scale", c.grasp_depth_scale, Range::positive());
  c.grooved_angle_stddev_factor = r.number("grooved_angle_stddev_factor", c.grooved_angle_stddev_factor, Range::positive());
  c.padded_clearance_deviation_factor =
      r.number("padded_clearance_deviation_factor", c.padded_clearance_deviation_factor, Range::positive());
  PlanParams p;
  if (const auto pl = r.find("plan")) {
    pl->keys({"tip_clearance", "palm_clearance", "pad_rays_across", "pad_rays_along", "threads", "exhaustive"});
    p.tip_clearance = pl->number("tip_clearance", p.tip_clearance, Range::non_negative(1.0));
    p.palm_clearance = pl->number("palm_clearance", p.palm_clearance, Range::non_negative(1.0));
    p.pad_rays_across = pl->integer("pad_rays_across", p.pad_rays_across, 1, 1000);
    p.pad_rays_along = pl->integer("pad_rays_along", p.pad_rays_along, 1, 1000);
    p.threads = pl->integer("threads", p.threads, 0, 1024);
    p.exhaustive = pl->boolean("exhaustive", p.exhaustive);
  }
  return {c, p};
}

}  // namespace

CriteriaWeights load_weights(const std::filesystem::path& file) { return read_weights_file(file).first; }

PlanParams load_plan_params(const std::filesystem::path& file) { return read_weights_file(file).second; }

namespace {

/// Shortest text that reads back as the same double, with a ".0" on integers.
std::string num(double v) {
  std::string s = format_shortest(v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

/// "key: value" padded so the comment starts at column `col`.
std::string line(const std::string& key_value, const std::string& comment, std::size_t col = 32) {
  std::string s = key_value;
  if (s.size() < col) s.append(col - s.size(), ' ');
  else s += ' ';
  return s + "# " + comment + "\n";
}

}  // namespace

std::string weights_yaml(const CriteriaWeights& c, const PlanParams& p, const std::string& header) {
  const CriterionWeights& w = c.weights;
  std::string s = header;
  s += "# Criteria weights, thresholds and normalisation scales (CriteriaWeights). Format: docs/formats.md.\n";
  s += line("weights:", "dimensionless, >= 0, sum > 0");
  s += line("  clearance: " + num(w.clearance), "object clearance");
  s += line("  centroid_distance: " + num(w.centroid_distance), "gripper centre to object centroid");
  s += line("  height: " + num(w.height), "grasp height");
  s += line("  angle_stddev: " + num(w.angle_stddev), "surface-angle standard deviation");
  s += line("  clearance_deviation: " + num(w.clearance_deviation), "maximum clearance deviation");
  s += line("  surface_contact: " + num(w.surface_contact), "extrusions touched");
  s += line("  friction_alignment: " + num(w.friction_alignment), "worst contact angle vs the friction cone");
  s += line("  gravity_torque: " + num(w.gravity_torque), "gravity lever arm about the closing axis");
  s += line("  wrench_quality: " + num(w.wrench_quality), "Ferrari-Canny epsilon of the predicted pad contacts");
  s += line("  contact_area: " + num(w.contact_area), "predicted pad contact area, the smaller side");
  s += line("  grasp_depth: " + num(w.grasp_depth), "extent of the object between the pads along the approach");
  s += line("clearance_min: " + num(c.clearance_min), "m: a smaller gap eliminates the candidate");
  s += line("clearance_max: " + num(c.clearance_max), "m: the normalised clearance peaks here, degrades beyond");
  s += line("centroid_distance_scale: " + num(c.centroid_distance_scale), "m: distance at which the normalised value reaches 0");
  s += line("height_scale: " + num(c.height_scale), "m: grasp height at which the normalised value reaches 1");
  s += line("angle_stddev_scale: " + num(c.angle_stddev_scale), "rad: stddev at which the normalised value reaches 0");
  s += line("clearance_deviation_scale: " + num(c.clearance_deviation_scale),
            "m: deviation at which the normalised value reaches 0");
  s += line("surface_contact_scale: " + num(c.surface_contact_scale), "extrusions at which the normalised value reaches 1");
  s += line("contact_tolerance: " + num(c.contact_tolerance), "m: an extrusion this close to a closed finger face touches it");
  s += line("min_score: " + num(c.min_score), "accept only candidates ranking above this");
  s += line("friction_alignment_scale: " + num(c.friction_alignment_scale),
            "worst contact angle / atan(friction) at which the normalised value reaches 0");
  s += line("gravity_torque_scale: " + num(c.gravity_torque_scale),
            "m: gravity lever arm about the closing axis at which the normalised value reaches 0");
  s += line("wrench_quality_scale: " + num(c.wrench_quality_scale), "wrench-space epsilon at which the normalised value reaches 1");
  s += line("contact_area_scale: " + num(c.contact_area_scale), "m^2: pad contact area at which the normalised value reaches 1");
  s += line("grasp_depth_scale: " + num(c.grasp_depth_scale), "m: grasp depth at which the normalised value reaches 1");
  s += line("grooved_angle_stddev_factor: " + num(c.grooved_angle_stddev_factor),
            "grooved fingers: angle_stddev_scale x this", 40);
  s += line("padded_clearance_deviation_factor: " + num(c.padded_clearance_deviation_factor),
            "padded fingers: clearance_deviation_scale x this", 40);
  s += line("plan:", "candidate generation and ray sampling (PlanParams)");
  s += line("  tip_clearance: " + num(p.tip_clearance), "m: gap kept below the finger tips / lower finger edge");
  s += line("  palm_clearance: " + num(p.palm_clearance), "m: gap kept between the palm and the object's top (top grasps)");
  s += line("  pad_rays_across: " + std::to_string(p.pad_rays_across), "rays per finger pad along its width (x_G), >= 1");
  s += line("  pad_rays_along: " + std::to_string(p.pad_rays_along), "rays per finger pad along its length (z_G), >= 1");
  s += line("  threads: " + std::to_string(p.threads), "evaluation threads; 0 = hardware concurrency capped at 2");
  s += line(std::string("  exhaustive: ") + (p.exhaustive ? "true" : "false"), "true: evaluate every candidate fully");
  return s;
}

}  // namespace graspcell
