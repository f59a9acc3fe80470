// Lift-trial and settle timings of the physics stage. Real-time factor =
// simulated s / wall s per iteration (per trial for BM_LiftTrial and
// BM_LiftTrialYcb, summed over threads for BM_TrialsOnThreads).
// BM_LiftTrialYcb and BM_DecomposeYcb read the YCB scans under
// $GRASPCELL_REAL_DATA/ycb (default: ../shared/data/ycb beside the source
// tree) and are skipped, saying so, when that directory is absent.
// BM_DecomposeHacd exists where Bullet Extras' HACD is installed.
#include <benchmark/benchmark.h>

#include "context.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "loop/loop.hpp"
#include "parsing/load.hpp"
#include "physics/physics.hpp"
#include "shapes/convex.hpp"
#include "shapes/generators.hpp"
#include "shapes/mesh.hpp"
#ifdef GRASPCELL_HACD
#include "hacd.hpp"
#endif

namespace graspcell {
namespace {

/// The shipped demo scene (scenes/demo.yaml): box 0.06 x 0.04 x 0.05 m,
/// 0.2 kg, and cylinder r 0.03 m, h 0.08 m, 0.25 kg, on the 0.6 m platform.
Scene demo_scene() { return load_scene(std::filesystem::path(GRASPCELL_SOURCE_DIR) / "scenes/demo.yaml"); }

/// A top grasp with its origin at p_WG (m): z_G = -z_W, closing along y_W.
Grasp top_grasp(const Eigen::Vector3d& p_WG, double opening) {
  Grasp grasp;
  grasp.X_WG = Eigen::Isometry3d::Identity();
  grasp.X_WG.linear().col(0) = -Eigen::Vector3d::UnitX();
  grasp.X_WG.linear().col(1) = Eigen::Vector3d::UnitY();
  grasp.X_WG.linear().col(2) = -Eigen::Vector3d::UnitZ();
  grasp.X_WG.translation() = p_WG;
  grasp.opening = opening;
  return grasp;
}

/// Centred top grasp on the demo box, tips 5 mm above the platform.
Grasp box_grasp(const SettledScene& st, const GripperSpec& g) {
  const Eigen::Vector3d c = st.X_WO[0].translation();
  return top_grasp({c.x(), c.y(), g.finger_length / 2 + 0.005}, 0.06);
}

/// Top grasp on the demo cylinder (origin 0.07 m up, opening 0.08 m).
Grasp cylinder_grasp(const SettledScene& st) {
  const Eigen::Vector3d c = st.X_WO[1].translation();
  return top_grasp({c.x(), c.y(), 0.07}, 0.08);
}

/// Runs the trial once per iteration; counters: real_time_factor (simulated
/// s per wall s, from the trials' own wall_ms), sim_s per trial, success (1
/// if every trial succeeded).
void time_trials(benchmark::State& state, const Scene& scene, const SettledScene& st, const GripperSpec& g,
                 const Grasp& grasp, const LiftProtocol& p) {
  double sim_s = 0.0;
  double wall_s = 0.0;
  bool success = true;
  for (auto _ : state) {
    const LiftOutcome out = run_lift_trial(scene, st, g, grasp, p);
    benchmark::DoNotOptimize(out.slip_mm);
    sim_s += out.sim_s;
    wall_s += out.wall_ms / 1000.0;
    success = success && out.success;
  }
  state.counters["real_time_factor"] = wall_s > 0.0 ? sim_s / wall_s : 0.0;
  state.counters["sim_s"] = sim_s / static_cast<double>(state.iterations());
  state.counters["success"] = success ? 1.0 : 0.0;
}

/// Args: step rate (1/s), solver iterations, shake (0/1), object (0 box, 1
/// cylinder), rolling-friction rows at gripper contacts (1 default, 0 none),
/// freeze_until_reached (0/1), cylinder_sides (32 default: the trial's prism;
/// 0: Bullet's implicit cylinder, GJK/EPA).
void BM_LiftTrial(benchmark::State& state) {
  const Scene scene = demo_scene();
  const SettledScene st = settle(scene, SettleParams{});
  const GripperSpec g;
  LiftProtocol p;
  p.time_step = 1.0 / static_cast<double>(state.range(0));
  p.solver_iterations = static_cast<int>(state.range(1));
  p.shake_enabled = state.range(2) != 0;
  p.pad_rolling_friction = state.range(4) != 0;
  p.freeze_until_reached = state.range(5) != 0;
  p.cylinder_sides = static_cast<int>(state.range(6));
  const Grasp grasp = state.range(3) == 0 ? box_grasp(st, g) : cylinder_grasp(st);
  time_trials(state, scene, st, g, grasp, p);
}
/// The robust verdict of the centred demo-box grasp (judge_grasps on one
/// thread: its nominal trial and the perturbed ensemble); counter trials =
/// perturbed trials used. Arg sat: LiftProtocol::gripper_sat. Its time over
/// BM_LiftTrial/rate:240/iters:20/shake:1/cyl:0/... is a verdict's cost in trials.
void BM_VerdictDemoBox(benchmark::State& state) {
  const Scene scene = demo_scene();
  const SettledScene st = settle(scene, SettleParams{});
  const GripperSpec g;
  LiftProtocol p;
  p.gripper_sat = state.range(0) != 0;
  const Grasp grasp = box_grasp(st, g);
  int trials = 0;
  for (auto _ : state) {
    const std::vector<Judgement> j = judge_grasps(scene, st, {&g}, {grasp}, {1}, p, 1);
    trials = j[0].verdict->trials;
    benchmark::DoNotOptimize(j[0].verdict->p_success);
  }
  state.counters["trials"] = trials;
}
BENCHMARK(BM_VerdictDemoBox)->ArgName("sat")->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

BENCHMARK(BM_LiftTrial)
    ->ArgNames({"rate", "iters", "shake", "cyl", "padroll", "freeze", "sides"})
    ->Args({240, 20, 1, 0, 1, 1, 32})
    ->Args({240, 20, 1, 0, 1, 0, 32})
    ->Args({240, 20, 1, 0, 0, 1, 32})
    ->Args({240, 10, 1, 0, 1, 1, 32})
    ->Args({240, 20, 0, 0, 1, 1, 32})
    ->Args({240, 10, 0, 0, 1, 1, 32})
    ->Args({1000, 20, 1, 0, 1, 1, 32})
    ->Args({240, 20, 1, 1, 1, 1, 32})
    ->Args({240, 20, 1, 1, 1, 0, 32})
    ->Args({240, 20, 1, 1, 0, 1, 32})
    ->Args({240, 10, 1, 1, 1, 1, 32})
    ->Args({240, 20, 1, 1, 1, 1, 16})
    ->Args({240, 20, 1, 1, 1, 1, 0})
    ->Unit(benchmark::kMillisecond);

/// A part twenty times lighter than the fingers: a standing tube of 1 mm
/// wall, 2.5 g, r 16.5 mm, squeezed across by the default gripper's 50 g
/// fingers from a top grasp 5 mm off its axis (the case of docs/physics.md,
/// "Finger mass" and "Refinement"). Args: finger_mass_ratio x 10 (10: the
/// default 1, the fingers at the tube's mass; 0: at the gripper's), and
/// refine_attempts. Counters: unstable (1 if the trial ended as an unstable
/// simulation), refinements, success.
void BM_LiftTrialLightTube(benchmark::State& state) {
  TubeParams t;
  t.radius = 0.0165;
  t.height = 0.058;
  t.wall = 0.001;
  ObjectSpec o;
  o.name = "tube";
  o.shape = make_tube(t);
  o.mass = 0.0025;
  o.friction = 0.6;
  o.X_WO = Eigen::Isometry3d::Identity();
  o.X_WO.translation() = Eigen::Vector3d(0.0, 0.0, t.height / 2 + 0.0005);
  Scene scene;
  scene.objects.push_back(o);
  const SettledScene st = settle(scene, SettleParams{});
  const GripperSpec g;
  LiftProtocol p;
  p.finger_mass_ratio = static_cast<double>(state.range(0)) / 10.0;
  p.refine_attempts = static_cast<int>(state.range(1));
  const Eigen::Vector3d c = st.X_WO[0].translation();
  const Grasp grasp = top_grasp({c.x() + 0.005, c.y(), g.finger_length / 2 + 0.005}, 0.1);
  LiftOutcome out;
  for (auto _ : state) {
    out = run_lift_trial(scene, st, g, grasp, p);
    benchmark::DoNotOptimize(out.slip_mm);
  }
  state.counters["unstable"] = out.failure == LiftFailure::UnstableSimulation ? 1.0 : 0.0;
  state.counters["refinements"] = out.refinements;
  state.counters["success"] = out.success ? 1.0 : 0.0;
}
BENCHMARK(BM_LiftTrialLightTube)
    ->ArgNames({"ratio_x10", "refine"})
    ->Args({10, 2})
    ->Args({0, 0})
    ->Args({0, 2})
    ->Unit(benchmark::kMillisecond);

/// The demo box trial with `n` more objects on the platform, a ring of
/// cylinders 0.15 m from the box that the gripper never reaches (the demo
/// cylinder included): what bystanders cost a trial, frozen or simulated.
void BM_LiftTrialBystanders(benchmark::State& state) {
  Scene scene = demo_scene();
  const ObjectSpec cylinder = scene.objects.at(1);
  scene.objects.resize(1);
  const Eigen::Vector3d box = scene.objects[0].X_WO.translation();
  const int n = static_cast<int>(state.range(0));
  for (int k = 0; k < n; ++k) {
    ObjectSpec o = cylinder;
    o.name = "cylinder_" + std::to_string(k);
    const double a = 2.0 * 3.14159265358979323846 * k / std::max(n, 1);
    o.X_WO.translation() = Eigen::Vector3d(box.x() + 0.15 * std::cos(a), box.y() + 0.15 * std::sin(a),
                                           cylinder.X_WO.translation().z());
    scene.objects.push_back(o);
  }
  const SettledScene st = settle(scene, SettleParams{});
  const GripperSpec g;
  LiftProtocol p;
  p.freeze_until_reached = state.range(1) != 0;
  time_trials(state, scene, st, g, box_grasp(st, g), p);
}
BENCHMARK(BM_LiftTrialBystanders)
    ->ArgNames({"n", "freeze"})
    ->Args({0, 1})
    ->Args({0, 0})
    ->Args({4, 1})
    ->Args({4, 0})
    ->Unit(benchmark::kMillisecond);

/// Eight box trials (default protocol) per iteration on `jobs` threads by the
/// product's trial runner (run_trials, loop/loop.hpp), as `graspcell execute
/// --jobs` runs them. trials_per_s of jobs 2 over jobs 1 is the parallel speed-up.
void BM_TrialsOnThreads(benchmark::State& state) {
  const Scene scene = demo_scene();
  const SettledScene st = settle(scene, SettleParams{});
  const GripperSpec g;
  const LiftProtocol p;
  const Grasp grasp = box_grasp(st, g);
  const int jobs = static_cast<int>(state.range(0));
  constexpr int kTrials = 8;
  const std::vector<const GripperSpec*> grippers(kTrials, &g);
  const std::vector<Grasp> grasps(kTrials, grasp);
  double sim_s = 0.0;
  for (auto _ : state)
    for (const LiftOutcome& o : run_trials(scene, st, grippers, grasps, p, jobs)) sim_s += o.sim_s;
  state.counters["trials_per_s"] =
      benchmark::Counter(static_cast<double>(kTrials) * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["real_time_factor"] = benchmark::Counter(sim_s, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_TrialsOnThreads)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

namespace fs = std::filesystem;

/// $GRASPCELL_REAL_DATA/ycb, else ../shared/data/ycb beside the source tree.
fs::path ycb_dir() {
  const char* env = std::getenv("GRASPCELL_REAL_DATA");
  const fs::path data = env != nullptr && *env != '\0' ? fs::path(env)
                                                     : fs::path(GRASPCELL_SOURCE_DIR) / ".." / "shared" / "data";
  return data / "ycb";
}

/// Marks the benchmark skipped, naming the missing scan directory.
void skip_without_scan(benchmark::State& state, const fs::path& dir) {
  const std::string why =
      "YCB scan not found: " + dir.string() + " (set GRASPCELL_REAL_DATA to the shared data directory)";
  state.SkipWithError(why.c_str());
}

/// Scans small enough for the default gripper's 0.10 m opening across y
/// (data set README, cm): gelatin box 7.2 x 6.7 x 8.9, tomato soup can
/// 6.8 x 6.8 x 10.2, mustard bottle 9.6 x 5.8 x 19.2.
const char* const kYcbScans[] = {"YcbGelatinBox", "YcbTomatoSoupCan", "YcbMustardBottle"};

/// The demo platform with one scan, 0.3 kg, friction 0.6, standing 2 mm above
/// the platform at the origin. Its pieces are the shipped V-HACD hulls
/// (`collision_vhacd.obj`), or decompose_mesh's when `shipped_hulls` is false.
Scene ycb_scene(const fs::path& scan_dir, bool shipped_hulls) {
  Scene scene = demo_scene();
  ObjectSpec ob;
  ob.name = scan_dir.filename().string();
  ob.shape.kind = ShapeKind::Mesh;
  ob.shape.generator = "mesh";
  ob.shape.mesh_path = scan_dir / "textured_simple_reoriented.obj";
  ob.shape.mesh = load_mesh(ob.shape.mesh_path, 1.0);
  ob.shape.pieces = shipped_hulls ? pieces_from_components(load_mesh(scan_dir / "collision_vhacd.obj", 1.0))
                                  : decompose_mesh(ob.shape.mesh);
  double z_min = ob.shape.mesh.vertices.front().z();
  for (const Eigen::Vector3d& v : ob.shape.mesh.vertices) z_min = std::min(z_min, v.z());
  ob.X_WO.translation() = Eigen::Vector3d(0.0, 0.0, 0.002 - z_min);
  ob.mass = 0.3;
  ob.friction = 0.6;
  scene.objects = {ob};
  return scene;
}

/// Top grasp across y_W over the settled scan's bounding box: the palm 5 mm
/// above its top (tips no lower than 5 mm above the platform), opened 20 mm
/// wider than the box (at most opening_max).
Grasp ycb_grasp(const Scene& scene, const SettledScene& st, const GripperSpec& g) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  for (const Eigen::Vector3d& v : scene.objects[0].shape.mesh.vertices) {
    const Eigen::Vector3d p_W = st.X_WO[0] * v;
    lo = lo.cwiseMin(p_W);
    hi = hi.cwiseMax(p_W);
  }
  const double z = std::max(hi.z() + 0.005 - g.finger_length / 2, g.finger_length / 2 + 0.005);
  return top_grasp({(lo.x() + hi.x()) / 2, (lo.y() + hi.y()) / 2, z}, std::min(hi.y() - lo.y() + 0.02, g.opening_max));
}

/// Args: scan (index into kYcbScans), hulls (0 shipped V-HACD, 1
/// decompose_mesh), sat (1: LiftProtocol::gripper_sat with
/// gripper_sat_fallback and taking_part_sat, the default; 2: without
/// taking_part_sat; 3: without either, SAT for gripper pairs alone; 0:
/// GJK/EPA). Default protocol otherwise (240 Hz, shake on). Compare its
/// real_time_factor with BM_LiftTrial's in the same run.
void BM_LiftTrialYcb(benchmark::State& state) {
  const fs::path dir = ycb_dir() / kYcbScans[state.range(0)];
  if (!fs::is_directory(dir)) {
    skip_without_scan(state, dir);
    return;
  }
  const Scene scene = ycb_scene(dir, state.range(1) == 0);
  const SettledScene st = settle(scene, SettleParams{});
  const GripperSpec g;
  LiftProtocol p;
  p.gripper_sat = state.range(2) != 0;
  p.gripper_sat_fallback = state.range(2) == 1 || state.range(2) == 2;
  p.taking_part_sat = state.range(2) == 1;
  const Grasp grasp = ycb_grasp(scene, st, g);
  time_trials(state, scene, st, g, grasp, p);
  state.counters["pieces"] = static_cast<double>(scene.objects[0].shape.pieces.size());
}
BENCHMARK(BM_LiftTrialYcb)
    ->ArgNames({"scan", "own_hulls", "sat"})
    ->ArgsProduct({{0, 1, 2}, {0, 1}, {1, 2, 3, 0}})
    ->Unit(benchmark::kMillisecond);

/// `decompose` on a full YCB scan (15 728 triangles) per iteration; counters:
/// pieces, triangles. Arg: scan (index into kYcbScans).
template <typename Decompose>
void time_decomposition(benchmark::State& state, const Decompose& decompose) {
  const fs::path dir = ycb_dir() / kYcbScans[state.range(0)];
  if (!fs::is_directory(dir)) {
    skip_without_scan(state, dir);
    return;
  }
  const TriangleMesh mesh = load_mesh(dir / "textured_simple_reoriented.obj", 1.0);
  std::size_t pieces = 0;
  for (auto _ : state) {
    const std::vector<ConvexPiece> out = decompose(mesh);
    benchmark::DoNotOptimize(out.data());
    pieces = out.size();
  }
  state.counters["pieces"] = static_cast<double>(pieces);
  state.counters["triangles"] = static_cast<double>(mesh.triangles.size());
}

/// decompose_mesh on a scan: what loading a mesh object without a
/// `collision:` file costs.
void BM_DecomposeYcb(benchmark::State& state) {
  time_decomposition(state, [](const TriangleMesh& mesh) { return decompose_mesh(mesh); });
}
BENCHMARK(BM_DecomposeYcb)->ArgName("scan")->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

#ifdef GRASPCELL_HACD
/// Bullet Extras' HACD on the same scans, with the comparison tool's default
/// settings (HacdParams{}: concavity 100, tools/decomposition); built only
/// where libbullet-extras-dev is installed. One iteration: it takes seconds.
void BM_DecomposeHacd(benchmark::State& state) {
  time_decomposition(state, [](const TriangleMesh& mesh) { return hacd_decompose(mesh, HacdParams{}); });
}
BENCHMARK(BM_DecomposeHacd)->ArgName("scan")->DenseRange(0, 2)->Iterations(1)->Unit(benchmark::kMillisecond);
#endif

void BM_SettleDemo(benchmark::State& state) {
  const Scene scene = demo_scene();
  double sim_s = 0.0;
  double wall_s = 0.0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const SettledScene st = settle(scene, SettleParams{});
    wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    benchmark::DoNotOptimize(st.X_WO.data());
    sim_s += st.settle_time;
  }
  state.counters["settle_time_s"] = sim_s / static_cast<double>(state.iterations());
  state.counters["real_time_factor"] = wall_s > 0.0 ? sim_s / wall_s : 0.0;
}
BENCHMARK(BM_SettleDemo)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace graspcell

GRASPCELL_BENCHMARK_MAIN()
