// compare_decompositions DIR: graspcell's convex decomposition (decompose_mesh)
// against Bullet Extras' HACD and the shipped V-HACD hulls on every object
// folder of DIR (YCB layout: <Name>/textured_simple_reoriented.obj and
// <Name>/collision_vhacd.obj). Prints Markdown tables: pieces, volumes
// against the mesh, decomposition time, and the lift outcomes of one fixed
// set of top grasps with each decomposition against the V-HACD run's
// (docs/physics.md, "Convex decomposition: graspcell's own against HACD").
#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "core/data_dir.hpp"
#include "core/stats.hpp"
#include "hacd.hpp"
#include "parsing/load.hpp"
#include "physics/physics.hpp"
#include "shapes/convex.hpp"
#include "shapes/mesh.hpp"
#include "volume.hpp"

namespace graspcell {
namespace {
namespace fs = std::filesystem;

constexpr const char* kMeshFile = "textured_simple_reoriented.obj";
constexpr const char* kShippedHulls = "collision_vhacd.obj";
constexpr double kDensity = 500.0;       ///< kg/m^3, as the scene generator gives mesh items
constexpr double kFriction = 0.6;        ///< object friction, the scene default
constexpr double kOffset = 0.01;         ///< m, grasp offsets from the bounding-box centre
constexpr double kYardstickShift = 1e-4; ///< m, the chaos yardstick's grasp shift along x_G

/// One way to get a mesh object's pieces. `decompose` gets the mesh and its
/// object folder; null for the yardstick, which reuses the shipped hulls.
struct Method {
  std::string name;
  std::function<std::vector<ConvexPiece>(const TriangleMesh&, const fs::path&)> decompose;
  double grasp_shift = 0.0;  ///< m along x_G added to every grasp (the yardstick)
};

/// A grasp of the fixed set, relative to the settled object's bounding box:
/// top grasp (z_G = -z_W) closing along x_W (axis 0) or y_W (axis 1), its
/// origin moved by `offset` (m, along x_G, y_G) from the box's centre.
struct GraspSpec {
  int gripper = 0;
  int axis = 0;
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();
};

/// The grasp set's trials on one settled object.
struct Run {
  SettledScene settled;
  std::vector<LiftOutcome> outcomes;  ///< in grasp_set order
};

/// What one method gave on one object. Trials from two starts: `upright`
/// (the scan as it is, 2 mm above the platform) and `rest` (the shipped
/// hulls' settled pose, resting_on_platform).
struct Row {
  std::string object, method;
  int pieces = 0, max_vertices = 0;
  double decompose_ms = 0.0;      ///< wall
  double decompose_cpu_ms = 0.0;  ///< CPU of the decomposing thread
  Coverage cover;
  Run upright, rest;
};

/// Everything the trials share.
struct TrialSetup {
  Scene base;  ///< the demo scene's platform and rig; objects replaced
  std::vector<GripperSpec> grippers;
  LiftProtocol protocol;
  SettleParams settle;
};

/// `--hacd C[,f][,e][,n]`: concavity C (HACD units, > 0), plus face (f),
/// extra (e) and neighbour (n) distance points.
HacdParams parse_hacd(const std::string& text) {
  std::stringstream in(text);
  std::string item;
  std::getline(in, item, ',');
  HacdParams p;
  size_t used = 0;
  try {
    p.concavity = std::stod(item, &used);
  } catch (const std::logic_error&) {
    used = 0;
  }
  if (used != item.size() || !(p.concavity > 0.0)) {
    throw CLI::ValidationError("--hacd", "concavity '" + item + "' in " + text + " is not a number > 0");
  }
  while (std::getline(in, item, ',')) {
    if (item == "f") p.add_face_points = true;
    else if (item == "e") p.add_extra_points = true;
    else if (item == "n") p.add_neighbour_points = true;
    else throw CLI::ValidationError("--hacd", "unknown flag '" + item + "' in " + text + " (f, e or n)");
  }
  return p;
}

std::vector<Method> methods(const std::vector<std::string>& hacd_settings) {
  std::vector<Method> out;
  out.push_back({"V-HACD (shipped)",
                 [](const TriangleMesh&, const fs::path& dir) {
                   return pieces_from_components(load_mesh(dir / kShippedHulls, 1.0));
                 }});
  out.push_back({"V-HACD, grasps +0.1 mm", nullptr, kYardstickShift});
  out.push_back({"graspcell decompose_mesh", [](const TriangleMesh& m, const fs::path&) { return decompose_mesh(m); }});
  for (const std::string& s : hacd_settings) {
    if (s == "none") continue;
    const HacdParams p = parse_hacd(s);
    out.push_back({"HACD " + s, [p](const TriangleMesh& m, const fs::path&) { return hacd_decompose(m, p); }});
  }
  return out;
}

Eigen::AlignedBox3d world_box(const TriangleMesh& mesh, const Eigen::Isometry3d& X_WO) {
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& v : mesh.vertices) box.extend(X_WO * v);
  return box;
}

/// The fixed grasp set: every gripper, both closing axes where the mesh
/// (frame O, as it starts upright) fits the opening with 5 mm each side, the
/// centre and +-kOffset along x_G and y_G.
std::vector<GraspSpec> grasp_set(const TriangleMesh& mesh, const std::vector<GripperSpec>& grippers) {
  const Eigen::Vector3d extent = world_box(mesh, Eigen::Isometry3d::Identity()).sizes();
  const Eigen::Vector2d offsets[] = {{0, 0}, {kOffset, 0}, {-kOffset, 0}, {0, kOffset}, {0, -kOffset}};
  std::vector<GraspSpec> out;
  for (size_t g = 0; g < grippers.size(); ++g) {
    for (int axis = 0; axis < 2; ++axis) {
      if (extent[axis] + 0.01 > grippers[g].opening_max) continue;
      for (const Eigen::Vector2d& o : offsets) out.push_back({static_cast<int>(g), axis, o});
    }
  }
  return out;
}

/// `spec` on the settled object's box: palm 5 mm above its top (finger tips
/// no lower than 5 mm above the platform), opened 20 mm wider than the box
/// along the closing axis (at most opening_max), moved `shift` along x_G.
Grasp make_grasp(const GraspSpec& spec, const GripperSpec& g, const Eigen::AlignedBox3d& box, double shift) {
  const Eigen::Vector3d y_G = spec.axis == 0 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d z_G = -Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d x_G = y_G.cross(z_G);
  Grasp grasp;
  grasp.gripper = g.name;
  grasp.X_WG.linear() << x_G, y_G, z_G;
  const Eigen::Vector3d c = box.center();
  const double z = std::max(box.max().z() + 0.005 - g.finger_length / 2, g.finger_length / 2 + 0.005);
  grasp.X_WG.translation() =
      Eigen::Vector3d(c.x(), c.y(), z) + (spec.offset.x() + shift) * x_G + spec.offset.y() * y_G;
  grasp.opening = std::min(box.sizes()[spec.axis] + 0.02, g.opening_max);
  return grasp;
}

/// X_WO with its orientation and x, y, and z such that the lowest point of
/// `pieces` is 1 mm above the platform (their hulls' 1 mm margin touching it).
Eigen::Isometry3d resting_on_platform(const std::vector<ConvexPiece>& pieces, Eigen::Isometry3d X_WO) {
  double z_min = std::numeric_limits<double>::infinity();
  for (const ConvexPiece& piece : pieces) {
    for (const Eigen::Vector3d& p : piece.points) z_min = std::min(z_min, (X_WO * p).z());
  }
  X_WO.translation().z() += 0.001 - z_min;
  return X_WO;
}

/// The object alone on the demo platform, density kDensity, friction
/// kFriction, with `pieces`: upright 2 mm above the platform at the origin,
/// or, given `start`, at that pose lowered or raised onto the platform.
Scene object_scene(const Scene& base, const fs::path& dir, const TriangleMesh& mesh, std::vector<ConvexPiece> pieces,
                   const std::optional<Eigen::Isometry3d>& start) {
  ObjectSpec ob;
  ob.name = dir.filename().string();
  ob.shape.kind = ShapeKind::Mesh;
  ob.shape.generator = "mesh";
  ob.shape.mesh_path = dir / kMeshFile;
  ob.shape.mesh = mesh;
  ob.shape.pieces = std::move(pieces);
  ob.X_WO.translation() = Eigen::Vector3d(0.0, 0.0, 0.002 - world_box(mesh, Eigen::Isometry3d::Identity()).min().z());
  if (start) ob.X_WO = resting_on_platform(ob.shape.pieces, *start);
  ob.mass = kDensity * mesh_volume(mesh);
  ob.friction = kFriction;
  Scene scene = base;
  scene.objects = {ob};
  return scene;
}

Run run_grasps(const TrialSetup& setup, const Scene& scene, const std::vector<GraspSpec>& specs, double shift) {
  Run run;
  run.settled = settle(scene, setup.settle);
  const Eigen::AlignedBox3d box = world_box(scene.objects[0].shape.mesh, run.settled.X_WO[0]);
  for (const GraspSpec& s : specs) {
    const GripperSpec& g = setup.grippers[static_cast<size_t>(s.gripper)];
    run.outcomes.push_back(run_lift_trial(scene, run.settled, g, make_grasp(s, g, box, shift), setup.protocol));
  }
  return run;
}

std::mutex log_mutex;  ///< one progress line at a time from the object threads

/// CPU time of the calling thread (ms): decomposition cost on a loaded machine.
double thread_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

/// Every method's row on the object in `dir`; the first method (the shipped
/// hulls) is the reference, and its upright run's settled pose every rest
/// run's start.
std::vector<Row> measure_object(const fs::path& dir, const std::vector<Method>& all, const TrialSetup* setup,
                                int cells) {
  const TriangleMesh mesh = load_mesh(dir / kMeshFile, 1.0);
  const std::vector<GraspSpec> specs = setup != nullptr ? grasp_set(mesh, setup->grippers) : std::vector<GraspSpec>{};
  std::vector<Row> rows;
  std::vector<ConvexPiece> shipped;
  for (const Method& m : all) {
    Row row;
    row.object = dir.filename().string();
    row.method = m.name;
    std::vector<ConvexPiece> pieces = shipped;
    if (m.decompose) {
      const auto start = std::chrono::steady_clock::now();
      const double cpu_start = thread_cpu_ms();
      pieces = m.decompose(mesh, dir);
      row.decompose_cpu_ms = thread_cpu_ms() - cpu_start;
      row.decompose_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
      if (shipped.empty()) shipped = pieces;
    }
    row.pieces = static_cast<int>(pieces.size());
    for (const ConvexPiece& p : pieces) row.max_vertices = std::max(row.max_vertices, static_cast<int>(p.points.size()));
    row.cover = coverage(mesh, pieces, cells);
    if (setup != nullptr && !pieces.empty()) {
      row.upright = run_grasps(*setup, object_scene(setup->base, dir, mesh, pieces, std::nullopt), specs, m.grasp_shift);
      const Run& reference = rows.empty() ? row.upright : rows.front().upright;
      row.rest = run_grasps(*setup, object_scene(setup->base, dir, mesh, pieces, reference.settled.X_WO[0]), specs,
                            m.grasp_shift);
    }
    const std::lock_guard<std::mutex> lock(log_mutex);
    std::cerr << row.object << " / " << row.method << ": " << row.pieces << " pieces, " << row.decompose_cpu_ms
              << " ms CPU, " << row.decompose_ms << " ms wall\n";
    rows.push_back(std::move(row));
  }
  return rows;
}

int lifted(const Run& r) {
  return static_cast<int>(std::count_if(r.outcomes.begin(), r.outcomes.end(), [](const LiftOutcome& o) { return o.success; }));
}

int unstable(const Run& r) {
  return static_cast<int>(std::count_if(r.outcomes.begin(), r.outcomes.end(), [](const LiftOutcome& o) {
    return o.failure == LiftFailure::UnstableSimulation;
  }));
}

/// Trials of `r` whose success equals the reference run's on the same grasp.
int agreeing(const Run& r, const Run& reference) {
  int n = 0;
  for (size_t i = 0; i < r.outcomes.size() && i < reference.outcomes.size(); ++i) {
    n += r.outcomes[i].success == reference.outcomes[i].success ? 1 : 0;
  }
  return n;
}

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string percent(double v) { return fixed(100.0 * v, 1); }

/// Settled pose of `r` against `reference`'s: "d mm / a deg".
std::string settle_difference(const Run& r, const Run& reference) {
  if (r.settled.X_WO.empty() || reference.settled.X_WO.empty()) return "—";
  const Eigen::Isometry3d& a = r.settled.X_WO[0];
  const Eigen::Isometry3d& b = reference.settled.X_WO[0];
  const double angle = Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() * 180.0 / M_PI;
  return fixed(1000.0 * (a.translation() - b.translation()).norm(), 1) + " / " + fixed(angle, 1);
}

/// "lifted/n | same/n" of `r` against the reference's upright run.
std::string trial_cells(const Run& r, const Run& reference) {
  const std::string n = std::to_string(r.outcomes.size());
  return std::to_string(lifted(r)) + "/" + n + " | " + std::to_string(agreeing(r, reference)) + "/" + n;
}

void print_object_table(const std::vector<Row>& rows) {
  std::cout << "| object | decomposition | pieces (max vertices) | ms CPU (wall) | Σ hull vol / mesh − 1 | filled | "
               "missed | settled Δ, upright; from rest (mm / deg) | lifted, upright | same as V-HACD, upright | lifted, from rest | same as "
               "V-HACD, from rest | unstable |\n"
               "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  const Row* reference = nullptr;
  for (const Row& r : rows) {
    if (reference == nullptr || reference->object != r.object) reference = &r;
    std::cout << "| " << r.object << " | " << r.method << " | " << r.pieces << " (" << r.max_vertices << ") | "
              << fixed(r.decompose_cpu_ms, 0) << " (" << fixed(r.decompose_ms, 0) << ") | "
              << percent(r.cover.hull_sum) << " % | " << percent(r.cover.filled) << " % | "
              << percent(r.cover.missed) << " % | " << settle_difference(r.upright, reference->upright) << "; "
              << settle_difference(r.rest, reference->upright) << " | "
              << trial_cells(r.upright, reference->upright) << " | " << trial_cells(r.rest, reference->upright)
              << " | " << unstable(r.upright) + unstable(r.rest) << " |\n";
  }
}

/// A method's figures summed over the objects.
struct Totals {
  int objects = 0, min_pieces = 1 << 30, max_pieces = 0;
  double cpu_ms = 0.0, hull = 0.0, filled = 0.0, missed = 0.0;
  int trials = 0, lifted_upright = 0, same_upright = 0, lifted_rest = 0, same_rest = 0, unstable = 0;
};

Totals totals(const std::vector<Row>& rows, const std::string& method) {
  Totals t;
  const Row* reference = nullptr;
  for (const Row& r : rows) {
    if (reference == nullptr || reference->object != r.object) reference = &r;
    if (r.method != method) continue;
    ++t.objects;
    t.min_pieces = std::min(t.min_pieces, r.pieces);
    t.max_pieces = std::max(t.max_pieces, r.pieces);
    t.cpu_ms += r.decompose_cpu_ms;
    t.hull += std::abs(r.cover.hull_sum);
    t.filled += r.cover.filled;
    t.missed += r.cover.missed;
    t.trials += static_cast<int>(r.upright.outcomes.size());
    t.lifted_upright += lifted(r.upright);
    t.same_upright += agreeing(r.upright, reference->upright);
    t.lifted_rest += lifted(r.rest);
    t.same_rest += agreeing(r.rest, reference->upright);
    t.unstable += unstable(r.upright) + unstable(r.rest);
  }
  return t;
}

/// "p % [lo, hi]": share and Wilson 95 % interval.
std::string share(int k, int n) {
  if (n == 0) return "—";
  const auto [lo, hi] = wilson_interval(k, n);
  return percent(static_cast<double>(k) / n) + " % [" + percent(lo) + ", " + percent(hi) + "]";
}

/// One line per method over all objects: means of the volume measures, the
/// trials pooled, agreement with its Wilson 95 % interval.
void print_summary(const std::vector<Row>& rows) {
  std::cout << "\n| decomposition | objects | pieces (range) | mean ms CPU | mean abs(Σ hull − 1) | mean filled | mean "
               "missed | trials per start | lifted, upright | same as V-HACD, upright [95 %] | lifted, from rest | "
               "same as V-HACD, from rest [95 %] | unstable |\n"
               "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::vector<std::string> order;
  for (const Row& r : rows) {
    if (std::find(order.begin(), order.end(), r.method) == order.end()) order.push_back(r.method);
  }
  for (const std::string& method : order) {
    const Totals t = totals(rows, method);
    std::cout << "| " << method << " | " << t.objects << " | " << t.min_pieces << "-" << t.max_pieces << " | "
              << fixed(t.cpu_ms / t.objects, 0) << " | " << percent(t.hull / t.objects) << " % | "
              << percent(t.filled / t.objects) << " % | " << percent(t.missed / t.objects) << " % | " << t.trials
              << " | " << t.lifted_upright << " | " << share(t.same_upright, t.trials) << " | " << t.lifted_rest
              << " | " << share(t.same_rest, t.trials) << " | " << t.unstable << " |\n";
  }
}

/// Every trial as a CSV line (the decomposition's name quoted: it may hold commas).
void write_trials_csv(const fs::path& file, const std::vector<Row>& rows) {
  std::ofstream out(file);
  out << "object,decomposition,start,grasp,success,failure,slip_mm\n";
  for (const Row& r : rows) {
    for (const auto& [start, run] : {std::pair<const char*, const Run*>{"upright", &r.upright}, {"rest", &r.rest}}) {
      for (size_t i = 0; i < run->outcomes.size(); ++i) {
        const LiftOutcome& o = run->outcomes[i];
        out << r.object << ",\"" << r.method << "\"," << start << "," << i << "," << (o.success ? 1 : 0) << ","
            << (o.failure ? name(*o.failure) : "") << "," << fixed(o.slip_mm, 3) << "\n";
      }
    }
  }
}

/// measure_object on every folder, `jobs` folders at a time (rows in folder order).
std::vector<Row> measure_all(const std::vector<fs::path>& dirs, const std::vector<Method>& all,
                             const TrialSetup* setup, int cells, int jobs) {
  std::vector<std::vector<Row>> per_dir(dirs.size());
  std::vector<std::exception_ptr> errors(dirs.size());
  std::atomic<size_t> next{0};
  auto work = [&] {
    for (size_t i = next++; i < dirs.size(); i = next++) {
      try {
        per_dir[i] = measure_object(dirs[i], all, setup, cells);
      } catch (...) {
        errors[i] = std::current_exception();  // rethrown below: a bad file fails the run, not the process
      }
    }
  };
  std::vector<std::thread> threads;
  for (int j = 1; j < jobs; ++j) threads.emplace_back(work);
  work();
  for (std::thread& t : threads) t.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  std::vector<Row> rows;
  for (std::vector<Row>& r : per_dir) rows.insert(rows.end(), std::make_move_iterator(r.begin()), std::make_move_iterator(r.end()));
  return rows;
}

std::vector<fs::path> object_dirs(const fs::path& data, const std::vector<std::string>& only) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(data)) {
    const std::string name = e.path().filename().string();
    if (!fs::is_regular_file(e.path() / kMeshFile) || !fs::is_regular_file(e.path() / kShippedHulls)) continue;
    if (!only.empty() && std::find(only.begin(), only.end(), name) == only.end()) continue;
    out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  if (out.empty()) {
    throw std::runtime_error("no object folder in " + data.string() + " holds both " + kMeshFile + " and " +
                             kShippedHulls + (only.empty() ? "" : " among --objects"));
  }
  return out;
}

TrialSetup trial_setup() {
  const fs::path data = data_dir();
  TrialSetup s;
  s.base = load_scene(data / "scenes/demo.yaml");
  for (const char* g : {"two_one_flat", "two_one_grooved", "two_one_padded"}) {
    s.grippers.push_back(load_gripper(data / "grippers" / (std::string(g) + ".yaml")));
  }
  s.protocol = load_protocol(data / "scenes/config/lift_protocol.yaml");
  s.settle = load_settle(data / "scenes/config/lift_protocol.yaml");
  return s;
}

}  // namespace
}  // namespace graspcell

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  CLI::App app{"Convex decompositions of mesh objects compared: graspcell's, Bullet Extras' HACD, shipped V-HACD"};
  fs::path data;
  int jobs = 1, cells = 96;
  bool no_trials = false;
  std::vector<std::string> only;
  std::vector<std::string> hacd = {"100", "30,f"};
  fs::path csv;
  app.add_option("DIR", data, "folder of object folders (<Name>/textured_simple_reoriented.obj, collision_vhacd.obj)")
      ->required()
      ->check(CLI::ExistingDirectory);
  app.add_option("--jobs", jobs, "objects measured at a time (one thread each)")->check(CLI::Range(1, 64));
  app.add_option("--cells", cells, "grid cells along a mesh's longest extent for the volume measures")
      ->check(CLI::Range(8, 512));
  app.add_option("--objects", only, "only these object folders")->delimiter(',');
  app.add_option("--hacd", hacd, "HACD settings C[,f][,e][,n] separated by ';': concavity C (the diagonal is 2000), "
                                 "face/extra/neighbour distance points; 'none': no HACD")
      ->delimiter(';');
  app.add_flag("--no-trials", no_trials, "volumes and times only");
  app.add_option("--trials-csv", csv, "write every trial's outcome here");
  CLI11_PARSE(app, argc, argv);
  try {
    const std::vector<graspcell::Method> all = graspcell::methods(hacd);
    const graspcell::TrialSetup setup = graspcell::trial_setup();
    const std::vector<graspcell::Row> rows =
        graspcell::measure_all(graspcell::object_dirs(data, only), all, no_trials ? nullptr : &setup, cells, jobs);
    graspcell::print_object_table(rows);
    graspcell::print_summary(rows);
    if (!csv.empty()) graspcell::write_trials_csv(csv, rows);
  } catch (const std::exception& e) {
    std::cerr << "compare_decompositions: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
