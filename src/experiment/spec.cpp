// The experiment file: read and validated here, in one place (docs/experiments.md).
#include <algorithm>
#include <cstdlib>
#include <map>
#include <set>

#include "core/data_dir.hpp"
#include "core/errors.hpp"
#include "experiment/experiment.hpp"
#include "parsing/load.hpp"
#include "parsing/yaml_reader.hpp"
#include "rank/success_model.hpp"
#include "scenegen/generate.hpp"

namespace graspcell {
namespace fs = std::filesystem;
using yaml::Range;
using yaml::Reader;
using nlohmann::json;

namespace {

/// Expands ${VAR} and ${VAR:-DEFAULT} from the environment (DEFAULT when VAR
/// is unset or empty); an unset ${VAR} without a default is an error.
std::string expand_env(const Reader& node, const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '$' && i + 1 < text.size() && text[i + 1] == '{') {
      const std::size_t end = text.find('}', i + 2);
      if (end == std::string::npos) node.fail("unterminated ${ in '" + text + "'");
      std::string name = text.substr(i + 2, end - i - 2);
      std::optional<std::string> fallback;
      if (const std::size_t dash = name.find(":-"); dash != std::string::npos) {
        fallback = name.substr(dash + 2);
        name.resize(dash);
      }
      const char* value = std::getenv(name.c_str());
      if (value && *value)
        out += value;
      else if (fallback)
        out += *fallback;
      else
        node.fail("environment variable " + name + " is not set (used in '" + text + "')");
      i = end;
    } else {
      out += text[i];
    }
  }
  return out;
}

/// A path of the experiment file: ${VAR} expanded, relative to the file's folder.
fs::path read_path(const Reader& node) {
  const fs::path p = expand_env(node, node.as_string());
  if (p.empty()) node.fail("empty path");
  const fs::path full = p.is_absolute() ? p : node.file().parent_path() / p;
  fs::path normal = fs::absolute(full).lexically_normal();
  if (normal.filename().empty() && normal.has_relative_path()) normal = normal.parent_path();  // "dir/." -> "dir"
  return normal;
}

fs::path existing_file(const Reader& node) {
  const fs::path p = read_path(node);
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) node.fail("file not found: " + p.string());
  return p;
}

bool read_bool(const Reader& node) {
  const std::string v = node.as_string();
  if (v != "true" && v != "false") node.fail("expected true or false, got '" + v + "'");
  return v == "true";
}

/// `mesh_names`, checked against `mesh_dirs` (absolute, existing): each name
/// names a mesh in one of them, each of them holds a named mesh.
std::vector<std::string> read_mesh_names(const Reader& list, const std::vector<fs::path>& mesh_dirs) {
  if (mesh_dirs.empty()) list.fail("needs mesh_dirs: there is no mesh to choose from");
  std::vector<std::vector<std::string>> present;
  for (const fs::path& dir : mesh_dirs) {
    try {
      present.push_back(mesh_names_in(dir));
    } catch (const InputError& e) {
      list.fail(e.message());
    }
  }
  std::vector<std::string> names;
  for (const Reader& item : list.as_list()) {
    const std::string name = item.as_string();
    const bool found = std::any_of(present.begin(), present.end(), [&](const std::vector<std::string>& in) {
      return std::find(in.begin(), in.end(), name) != in.end();
    });
    if (!found) item.fail("no mesh named '" + name + "' (folder name or file stem) in the mesh directories");
    if (std::find(names.begin(), names.end(), name) != names.end()) item.fail("'" + name + "' is listed twice");
    names.push_back(name);
  }
  if (names.empty()) list.fail("empty list: leave the key out to draw every mesh");
  for (std::size_t d = 0; d < mesh_dirs.size(); ++d) {
    const bool any = std::any_of(names.begin(), names.end(), [&](const std::string& n) {
      return std::find(present[d].begin(), present[d].end(), n) != present[d].end();
    });
    if (!any) list.fail("none of the listed meshes is in " + mesh_dirs[d].string());
  }
  return names;
}

GeneratedScenes read_generated(const Reader& r, const std::optional<fs::path>& mesh_dir_override) {
  r.keys({"count", "seeds", "objects", "pile_fraction", "bagged_fraction", "kinds", "mesh_dirs", "mesh_fraction",
          "mesh_names", "projector", "focal_length", "baseline", "scale", "thin_fraction"});
  GeneratedScenes g;
  const auto count = r.find("count");
  const auto seeds = r.find("seeds");
  if (count && seeds) r.fail_at("seeds", "give either count or seeds, not both");
  if (!count && !seeds) r.fail("missing count or seeds: [first, last]");
  if (count) {
    g.count = static_cast<std::uint64_t>(count->as_integer(1, static_cast<long long>(ExperimentLimits::max_scenes)));
  } else {
    const std::vector<Reader> range = seeds->as_list();
    if (range.size() != 2) seeds->fail("expected [first, last] (generation indices, inclusive)");
    g.first = range[0].as_uint64();
    const std::uint64_t last = range[1].as_uint64();
    if (last < g.first) seeds->fail("last " + std::to_string(last) + " < first " + std::to_string(g.first));
    if (last - g.first >= ExperimentLimits::max_scenes)
      seeds->fail("more than " + std::to_string(ExperimentLimits::max_scenes) + " scenes");
    g.count = last - g.first + 1;
  }
  if (const auto objects = r.find("objects")) {
    const std::vector<Reader> range = objects->as_list();
    if (range.size() != 2) objects->fail("expected [min, max] objects per scene");
    g.objects_min = static_cast<int>(range[0].as_integer(1, Limits::max_objects));
    g.objects_max = static_cast<int>(range[1].as_integer(1, Limits::max_objects));
    if (g.objects_max < g.objects_min)
      objects->fail("max " + std::to_string(g.objects_max) + " < min " + std::to_string(g.objects_min));
  }
  g.pile_fraction = r.number("pile_fraction", g.pile_fraction, Range::closed(0.0, 1.0));
  g.bagged_fraction = r.number("bagged_fraction", g.bagged_fraction, Range::closed(0.0, 1.0));
  g.mesh_fraction = r.number("mesh_fraction", g.mesh_fraction, Range::closed(0.0, 1.0));
  if (const auto projector = r.find("projector")) g.projector = read_bool(*projector);
  g.focal_length = r.number("focal_length", g.focal_length, Range::positive(1e4));
  g.baseline = r.number("baseline", g.baseline, Range::positive(1.0));
  if (const auto problem = generated_rig_problem(g.focal_length, g.baseline)) {
    // The key at fault, or the other one if only that was given.
    const std::string key = problem->baseline ? "baseline" : "focal_length";
    r.fail_at(r.has(key) ? key : (problem->baseline ? "focal_length" : "baseline"), problem->message);
  }
  if (const auto scale = r.find("scale")) {
    const std::vector<Reader> range = scale->as_list();
    if (range.size() != 2) scale->fail("expected [min, max], the size factor of procedural objects");
    const Range allowed = Range::closed(generated_scale_min, generated_scale_max);
    g.scale_min = range[0].as_number(allowed);
    g.scale_max = range[1].as_number(allowed);
    if (g.scale_max < g.scale_min) scale->fail("max " + detail::fmt(g.scale_max) + " < min " + detail::fmt(g.scale_min));
  }
  g.thin_fraction = r.number("thin_fraction", g.thin_fraction, Range::closed(0.0, 1.0));
  if (const auto kinds = r.find("kinds")) {
    const std::vector<std::string>& known = generator_kinds();
    for (const Reader& item : kinds->as_list()) {
      const std::string kind = item.as_string();
      if (std::find(known.begin(), known.end(), kind) == known.end()) {
        std::string list;
        for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
        item.fail("unknown generator kind '" + kind + "' (known: " + list + ")");
      }
      g.kinds.push_back(kind);
    }
  }
  if (const auto dirs = r.find("mesh_dirs")) {
    for (const Reader& item : dirs->as_list()) {
      fs::path dir = mesh_dir_override ? fs::absolute(*mesh_dir_override).lexically_normal() : read_path(item);
      std::error_code ec;
      if (!fs::is_directory(dir, ec))
        item.fail("mesh directory not found: " + dir.string() +
                  (mesh_dir_override ? " (from --mesh-dir)" : " (give another with --mesh-dir DIR)"));
      if (std::find(g.mesh_dirs.begin(), g.mesh_dirs.end(), dir) == g.mesh_dirs.end()) g.mesh_dirs.push_back(dir);
    }
  }
  if (const auto names = r.find("mesh_names")) g.mesh_names = read_mesh_names(*names, g.mesh_dirs);
  return g;
}

ExecuteSelection read_execute(const Reader& r) {
  r.keys({"top", "sample", "include_eliminated"});
  ExecuteSelection e;
  e.top = r.integer("top", e.top, 0, ExperimentLimits::max_selection);
  e.sample = r.integer("sample", e.sample, 0, ExperimentLimits::max_selection);
  if (e.top + e.sample > ExperimentLimits::max_selection)
    r.fail("top + sample over " + std::to_string(ExperimentLimits::max_selection));
  if (e.top + e.sample == 0) r.fail("top and sample are both 0: nothing would be executed");
  if (const auto inc = r.find("include_eliminated")) e.include_eliminated = read_bool(*inc);
  return e;
}

}  // namespace

ExperimentSpec load_experiment(const fs::path& file, const ExperimentOverrides& overrides) {
  const Reader root = Reader::open(file);
  root.keys({"name", "seed", "scenes", "generated", "grippers", "weights", "protocol", "execute", "sensing_truth"});
  ExperimentSpec spec;
  spec.file = fs::absolute(file).lexically_normal();
  spec.name = root.string("name", file.stem().string());
  if (const auto seed = root.find("seed")) spec.seed = seed->as_uint64();

  std::set<std::string> ids;
  if (const auto scenes = root.find("scenes")) {
    for (const Reader& entry : scenes->as_list()) {
      // A file name, or {file: NAME, pile: BOOL} (pile: whether the scene is a pile, for the rows).
      bool pile = false;
      Reader item = entry;
      if (entry.is_mapping()) {
        entry.keys({"file", "pile"});
        item = entry.at("file");
        if (const auto p = entry.find("pile")) pile = read_bool(*p);
      }
      const fs::path scene_file = existing_file(item);
      if (!ids.insert(scene_file.stem().string()).second)
        item.fail("two scene files are named '" + scene_file.stem().string() + "' (the scene id is the file's stem)");
      load_scene(scene_file);  // a bad scene is reported with its own file, line and key
      spec.scenes.push_back(scene_file);
      spec.scene_piles.push_back(pile);
    }
  }
  if (const auto generated = root.find("generated")) {
    generated->require_mapping();
    spec.generated = read_generated(*generated, overrides.mesh_dir);
    for (const std::string& id : ids)
      if (id.rfind("gen-", 0) == 0) root.fail_at("scenes", "scene file stem '" + id + "' clashes with generated ids");
  }
  if (spec.scenes.empty() && !spec.generated) root.fail("no scenes: give scenes (files), generated, or both");

  if (const auto grippers = root.find("grippers")) {
    std::map<std::string, int> names;
    for (const Reader& item : grippers->as_list()) {
      const fs::path g = existing_file(item);
      const std::string name = load_gripper(g).name;
      if (!names.emplace(name, item.line()).second) item.fail("gripper name '" + name + "' is used twice");
      spec.grippers.push_back(g);
    }
  }
  const fs::path data = data_dir();
  if (overrides.weights)
    spec.weights = fs::absolute(*overrides.weights).lexically_normal();
  else
    spec.weights = root.has("weights") ? existing_file(root.at("weights")) : data / "scenes/config/weights.yaml";
  if (overrides.ranker) {
    spec.ranker = fs::absolute(*overrides.ranker).lexically_normal();
    SuccessModel::load(*spec.ranker);
  }
  if (overrides.protocol)
    spec.protocol = fs::absolute(*overrides.protocol).lexically_normal();
  else
    spec.protocol = root.has("protocol") ? existing_file(root.at("protocol")) : data / "scenes/config/lift_protocol.yaml";
  load_weights(spec.weights);
  load_plan_params(spec.weights);
  load_protocol(spec.protocol);
  load_settle(spec.protocol);
  if (const auto execute = root.find("execute")) spec.execute = read_execute(*execute);
  if (const auto truth = root.find("sensing_truth")) spec.sensing_truth = read_bool(*truth);
  return spec;
}

json spec_to_json(const ExperimentSpec& spec) {
  auto paths = [](const std::vector<fs::path>& v) {
    json a = json::array();
    for (const fs::path& p : v) a.push_back(p.string());
    return a;
  };
  json j = {{"file", spec.file.string()},
            {"name", spec.name},
            {"seed", spec.seed},
            {"scenes", paths(spec.scenes)},
            {"scene_piles", spec.scene_piles},
            {"grippers", paths(spec.grippers)},
            {"weights", spec.weights.string()},
            {"protocol", spec.protocol.string()},
            {"execute",
             {{"top", spec.execute.top},
              {"sample", spec.execute.sample},
              {"include_eliminated", spec.execute.include_eliminated}}},
            {"generated", nullptr}};
  // Only when on: runs without it keep the experiment.json they had.
  if (spec.sensing_truth) j["sensing_truth"] = true;
  if (spec.ranker) j["ranker"] = spec.ranker->string();
  if (spec.generated) {
    const GeneratedScenes& g = *spec.generated;
    j["generated"] = {{"first", g.first},
                      {"count", g.count},
                      {"objects", {g.objects_min, g.objects_max}},
                      {"pile_fraction", g.pile_fraction},
                      {"bagged_fraction", g.bagged_fraction},
                      {"kinds", g.kinds},
                      {"mesh_dirs", paths(g.mesh_dirs)},
                      {"mesh_fraction", g.mesh_fraction}};
    // Only when set: experiments drawing every mesh keep the experiment.json they had.
    if (!g.mesh_names.empty()) j["generated"]["mesh_names"] = g.mesh_names;
    // Only when on: passive experiments keep the experiment.json they had.
    if (g.projector) j["generated"]["projector"] = true;
    // Only when set: experiments without them keep the experiment.json they had.
    if (g.scale_min != 1.0 || g.scale_max != 1.0) j["generated"]["scale"] = {g.scale_min, g.scale_max};
    if (g.thin_fraction > 0.0) j["generated"]["thin_fraction"] = g.thin_fraction;
    if (g.focal_length != GeneratedScenes{}.focal_length || g.baseline != GeneratedScenes{}.baseline) {
      j["generated"]["focal_length"] = g.focal_length;
      j["generated"]["baseline"] = g.baseline;
    }
  }
  return j;
}

std::uint64_t scene_draw_seed(std::uint64_t scene_seed, int draw) {
  if (draw == 0) return scene_seed;
  return derive_seed(derive_seed(scene_seed, 4), static_cast<std::uint64_t>(draw)) >> 11;  // 53 bits, as the scene seed
}

std::vector<SceneJob> experiment_scenes(const ExperimentSpec& spec, const fs::path& out_dir) {
  std::vector<SceneJob> jobs;
  for (const fs::path& f : spec.scenes) {
    SceneJob job;
    job.index = static_cast<int>(jobs.size());
    job.id = f.stem().string();
    job.file = f;
    job.pile = spec.scene_piles[jobs.size()];
    jobs.push_back(job);
  }
  if (spec.generated) {
    const GeneratedScenes& g = *spec.generated;
    for (std::uint64_t k = g.first; k < g.first + g.count; ++k) {
      SceneJob job;
      job.index = static_cast<int>(jobs.size());
      std::string digits = std::to_string(k);
      if (digits.size() < 6) digits.insert(0, 6 - digits.size(), '0');
      job.id = "gen-" + digits;
      job.generated = true;
      job.generation_index = k;
      job.seed = derive_seed(spec.seed, k) >> 11;  // 53 bits: exact as a JSON number in any reader
      // Independent draws of the scene's layout, each its own derived stream.
      const std::uint64_t objects_draw = derive_seed(job.seed, 1);
      const std::uint64_t pile_draw = derive_seed(job.seed, 2);
      const std::uint64_t mesh_draw = derive_seed(job.seed, 3);
      const auto span = static_cast<std::uint64_t>(g.objects_max - g.objects_min + 1);
      job.objects = g.objects_min + static_cast<int>(objects_draw % span);
      job.pile = static_cast<double>(pile_draw >> 11) * 0x1.0p-53 < g.pile_fraction;
      if (!g.mesh_dirs.empty()) job.mesh_dir = g.mesh_dirs[mesh_draw % g.mesh_dirs.size()];
      job.file = out_dir / "scenes" / (job.id + ".yaml");
      jobs.push_back(job);
    }
  }
  return jobs;
}

}  // namespace graspcell
