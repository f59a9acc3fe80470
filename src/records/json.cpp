#include "records/json.hpp"

#include <cmath>

#include "core/errors.hpp"

namespace graspcell {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const json& field(const json& j, const char* key, const fs::path& file, const std::string& path) {
  if (!j.is_object() || !j.contains(key)) throw InputError(file, 0, path + "." + key, "missing field");
  return j.at(key);
}

double number(const json& j, const fs::path& file, const std::string& key) {
  if (!j.is_number()) throw InputError(file, 0, key, "expected a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) throw InputError(file, 0, key, "not finite");
  return v;
}

template <int N>
Eigen::Matrix<double, N, 1> vector_of(const json& j, const fs::path& file, const std::string& key) {
  if (!j.is_array() || j.size() != N)
    throw InputError(file, 0, key, "expected a list of " + std::to_string(N) + " numbers");
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v[i] = number(j[static_cast<size_t>(i)], file, key);
  return v;
}

json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

}  // namespace

const char* kind_name(GraspKind kind) { return kind == GraspKind::Top ? "top" : "side"; }

json pose_to_json(const Eigen::Isometry3d& X) {
  const Eigen::Vector4d q = quaternion_xyzw(X);
  return {{"position", vec(X.translation())}, {"orientation", json::array({q[0], q[1], q[2], q[3]})}};
}

Eigen::Isometry3d pose_from_json(const json& j, const fs::path& file, const std::string& key) {
  const Eigen::Vector3d p = vector_of<3>(field(j, "position", file, key), file, key + ".position");
  const Eigen::Vector4d q = vector_of<4>(field(j, "orientation", file, key), file, key + ".orientation");
  if (q.norm() < 1e-9) throw InputError(file, 0, key + ".orientation", "zero quaternion");
  return make_pose(p, q);
}

json settled_to_json(const SettledScene& settled, const Scene& scene) {
  json objects = json::array();
  for (size_t i = 0; i < settled.X_WO.size(); ++i) {
    json o = pose_to_json(settled.X_WO[i]);
    o["name"] = scene.objects[i].name;
    objects.push_back(o);
  }
  return {{"objects", objects}, {"at_rest", settled.at_rest}, {"settle_time_s", settled.settle_time}};
}

SettledScene settled_from_json(const json& j, const Scene& scene, const fs::path& file) {
  const json& objects = field(j, "objects", file, "");
  if (!objects.is_array() || objects.size() != scene.objects.size())
    throw InputError(file, 0, "objects", "expected " + std::to_string(scene.objects.size()) +
                                             " settled objects (the scene's), got " +
                                             std::to_string(objects.is_array() ? objects.size() : 0));
  SettledScene settled;
  for (size_t i = 0; i < objects.size(); ++i)
    settled.X_WO.push_back(pose_from_json(objects[i], file, "objects[" + std::to_string(i) + "]"));
  settled.at_rest = j.value("at_rest", false);
  settled.settle_time = j.value("settle_time_s", 0.0);
  return settled;
}

json model_to_json(const SurfaceModel& model) {
  json objects = json::array();
  for (const ModelObject& o : model.objects) {
    json extrusions = json::array();
    for (const Extrusion& e : o.extrusions) {
      json polygon = json::array();
      for (const Eigen::Vector2d& v : e.polygon) polygon.push_back({v.x(), v.y()});
      extrusions.push_back({{"polygon", polygon}, {"z_bottom", e.z_bottom}, {"z_top", e.z_top}});
    }
    objects.push_back({{"id", o.id},
                       {"centroid", vec(o.centroid_W)},
                       {"z_top", o.z_top},
                       {"z_peak", o.z_peak},
                       {"point_count", o.point_count},
                       {"surfaces", surface_count(o)},
                       {"extrusions", extrusions}});
  }
  return {{"frame", "world"},
          {"platform", {{"normal", vec(model.platform_normal)}, {"offset", model.platform_offset}}},
          {"objects", objects}};
}

SurfaceModel model_from_json(const json& j, const fs::path& file) {
  SurfaceModel model;
  const json& platform = field(j, "platform", file, "");
  model.platform_normal = vector_of<3>(field(platform, "normal", file, "platform"), file, "platform.normal");
  model.platform_offset = number(field(platform, "offset", file, "platform"), file, "platform.offset");
  const json& objects = field(j, "objects", file, "");
  if (!objects.is_array()) throw InputError(file, 0, "objects", "expected a list");
  for (size_t i = 0; i < objects.size(); ++i) {
    const std::string key = "objects[" + std::to_string(i) + "]";
    ModelObject o;
    o.id = static_cast<int>(i);
    o.centroid_W = vector_of<3>(field(objects[i], "centroid", file, key), file, key + ".centroid");
    o.z_top = number(field(objects[i], "z_top", file, key), file, key + ".z_top");
    o.z_peak = objects[i].contains("z_peak") ? number(objects[i]["z_peak"], file, key + ".z_peak") : o.z_top;
    o.point_count = objects[i].value("point_count", 0);
    const json& extrusions = field(objects[i], "extrusions", file, key);
    if (!extrusions.is_array()) throw InputError(file, 0, key + ".extrusions", "expected a list");
    for (size_t k = 0; k < extrusions.size(); ++k) {
      const std::string ekey = key + ".extrusions[" + std::to_string(k) + "]";
      Extrusion e;
      const json& polygon = field(extrusions[k], "polygon", file, ekey);
      if (!polygon.is_array() || polygon.size() < 3)
        throw InputError(file, 0, ekey + ".polygon", "expected at least 3 vertices");
      for (const json& v : polygon) e.polygon.push_back(vector_of<2>(v, file, ekey + ".polygon"));
      e.z_bottom = number(field(extrusions[k], "z_bottom", file, ekey), file, ekey + ".z_bottom");
      e.z_top = number(field(extrusions[k], "z_top", file, ekey), file, ekey + ".z_top");
      if (!(e.z_top > e.z_bottom)) throw InputError(file, 0, ekey, "z_top must exceed z_bottom");
      o.extrusions.push_back(std::move(e));
    }
    model.objects.push_back(std::move(o));
  }
  return model;
}

std::optional<StoredGrasp> best_grasp_from_json(const json& j, const fs::path& file) {
  const json& best = field(j, "best", file, "");
  if (best.is_null()) return std::nullopt;
  if (!best.is_number_integer()) throw InputError(file, 0, "best", "expected a candidate id or null");
  const json& candidates = field(j, "candidates", file, "");
  if (!candidates.is_array()) throw InputError(file, 0, "candidates", "expected a list");
  for (size_t i = 0; i < candidates.size(); ++i) {
    const json& c = candidates[i];
    if (!c.is_object() || c.value("id", -1) != best.get<int>()) continue;
    const std::string key = "candidates[" + std::to_string(i) + "]";
    StoredGrasp stored;
    stored.id = best.get<int>();
    const json& gripper = field(c, "gripper", file, key);
    if (!gripper.is_string()) throw InputError(file, 0, key + ".gripper", "expected a gripper name");
    stored.grasp.gripper = gripper.get<std::string>();
    stored.grasp.X_WG = pose_from_json(field(c, "pose", file, key), file, key + ".pose");
    stored.grasp.opening = number(field(c, "opening", file, key), file, key + ".opening");
    return stored;
  }
  throw InputError(file, 0, "best", "no candidate has id " + std::to_string(best.get<int>()));
}

}  // namespace graspcell
