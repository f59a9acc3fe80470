/// The Python module's overhead on plan_cloud (docs/python.md), in one
/// process: the demo scene's stereo cloud (sensed once, outside the timed
/// loops) modelled and planned by the loop called from C++ (BM_PlanCloudCpp:
/// the cloud lent to LoopGiven, or copied into it: borrowed:0, Loop::run up
/// to the plan), and the same
/// through graspcell.plan_cloud from an embedded interpreter
/// (BM_PlanCloudPython: the numpy arrays read in place, the plan record out as Python
/// objects, or the best grasp only: plan:0) with the same inputs given as
/// views, or as files loaded at each call (files:1), then the C++ call again in the state the module's calls
/// left the process in (after_python). The ratio of BM_PlanCloudPython to
/// the C++ call in the same state is what the module adds (docs/python.md,
/// "Overhead"). The module is imported from the build's python/ folder.
#include <benchmark/benchmark.h>
#include <pybind11/embed.h>
#include <pybind11/numpy.h>

#include <cstring>
#include <filesystem>
#include <optional>

#include "context.hpp"
#include "paired.hpp"
#include "loop/loop.hpp"

namespace py = pybind11;

namespace graspcell {
namespace {

const std::filesystem::path kSource = GRASPCELL_SOURCE_DIR;
const std::filesystem::path kWeights = kSource / "scenes/config/weights.yaml";
const std::filesystem::path kProtocol = kSource / "scenes/config/lift_protocol.yaml";

/// The demo's inputs and its stereo cloud (the loop up to stereo, once).
struct Demo {
  LoopInputs inputs = load_loop_inputs(kSource / "scenes/demo.yaml", {}, kWeights, kProtocol);
  PointCloud cloud = [this] {
    LoopRequest request;
    request.last = Stage::Stereo;
    request.ground_truth = false;
    PointCloud c = *Loop().run(inputs, request).cloud;
    c.pixel.clear();  // a cloud from elsewhere: points and colours only, as plan_cloud takes it
    return c;
  }();
};

const Demo& demo() {
  static const Demo d;
  return d;
}

/// `borrowed`: the cloud lent to the loop (LoopGiven::borrowed_cloud), as the
/// module does; else copied into LoopGiven::cloud.
LoopResult plan_cloud_cpp(const Demo& d, bool borrowed) {
  LoopRequest request;
  request.last = Stage::Plan;
  LoopGiven given;
  if (borrowed) {
    given.borrowed_cloud = PointCloudView(d.cloud);
  } else {
    given.cloud = d.cloud;
  }
  return Loop().run(d.inputs, request, std::move(given));
}

/// borrowed 1: the cloud read in place; 0: copied in first (a baseline for what zero copy saves).
void BM_PlanCloudCpp(benchmark::State& state) {
  const Demo& d = demo();
  std::size_t candidates = 0;
  for (auto _ : state) {
    const LoopResult r = plan_cloud_cpp(d, state.range(0) != 0);
    candidates = r.plan->candidates.size();
    benchmark::DoNotOptimize(r.plan->best);
  }
  state.counters["points"] = static_cast<double>(d.cloud.points_W.size());
  state.counters["candidates"] = static_cast<double>(candidates);
}
BENCHMARK(BM_PlanCloudCpp)->Arg(1)->Arg(0)->ArgName("borrowed")->Unit(benchmark::kMillisecond)->UseRealTime();

/// The module, its arguments as numpy arrays and views, made once (and never
/// destroyed: Python objects must not outlive the interpreter's teardown).
struct Module {
  py::module_ graspcell;
  py::array_t<float> points;
  py::array_t<std::uint8_t> colours;
  py::object scene, gripper, weights, protocol;
};

const Module& module() {
  static const Module* m = [] {
    py::module_::import("sys").attr("path").attr("insert")(0, GRASPCELL_PYTHON_DIR);
    const Demo& d = demo();
    auto* n = new Module;
    n->graspcell = py::module_::import("graspcell");
    const auto rows = static_cast<py::ssize_t>(d.cloud.points_W.size());
    n->points = py::array_t<float>({rows, py::ssize_t{3}});
    std::memcpy(n->points.mutable_data(), d.cloud.points_W.data(), sizeof(float) * 3 * d.cloud.points_W.size());
    n->colours = py::array_t<std::uint8_t>({rows, py::ssize_t{3}});
    std::memcpy(n->colours.mutable_data(), d.cloud.rgb.data(), 3 * d.cloud.rgb.size());
    n->scene = n->graspcell.attr("load_scene")((kSource / "scenes/demo.yaml").string());
    n->gripper = n->graspcell.attr("load_gripper")(py::cast(d.inputs.scene.grippers.front().string()));
    n->weights = n->graspcell.attr("load_weights")(kWeights.string());
    n->protocol = n->graspcell.attr("load_protocol")(kProtocol.string());
    return n;
  }();
  return *m;
}

/// graspcell.plan_cloud on the demo cloud, the platform from the demo scene.
py::object call_plan_cloud(const Module& m, const py::list& grippers, const py::object& weights,
                           const py::object& protocol) {
  return m.graspcell.attr("plan_cloud")(m.points, py::arg("colours") = m.colours, py::arg("platform") = m.scene,
                                        py::arg("grippers") = grippers, py::arg("weights") = weights,
                                        py::arg("protocol") = protocol);
}

/// files 0: the gripper, weights and protocol as views; 1: as files, loaded
/// at each call. plan 1: the plan record read (made on first access); 0: the
/// best grasp only.
void BM_PlanCloudPython(benchmark::State& state) {
  const Module& m = module();
  const bool files = state.range(0) != 0;
  const bool read_plan = state.range(1) != 0;
  py::list grippers;
  grippers.append(files ? py::str(demo().inputs.scene.grippers.front().string()) : m.gripper);
  const py::object weights = files ? py::object(py::str(kWeights.string())) : m.weights;
  const py::object protocol = files ? py::object(py::str(kProtocol.string())) : m.protocol;
  std::size_t candidates = 0;
  for (auto _ : state) {
    const py::object r = call_plan_cloud(m, grippers, weights, protocol);
    benchmark::DoNotOptimize(r.attr("best")["id"].ptr());
    if (read_plan) candidates = py::len(r.attr("plan")["candidates"]);
  }
  state.counters["candidates"] = static_cast<double>(candidates);
}
BENCHMARK(BM_PlanCloudPython)
    ->Args({0, 1})
    ->Args({0, 0})
    ->Args({1, 1})
    ->ArgNames({"files", "plan"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
/// The C++ call and the module's call (files:0/plan:0) alternated within one
/// timed loop (paired.hpp): counters cpp_ms, python_ms, overhead_pct (wall)
/// and cpu_overhead_pct (the process's CPU time: the loop's threads and the
/// interpreter's). The repetitions' spread is their interval.
void BM_PlanCloudPaired(benchmark::State& state) {
  const Demo& d = demo();
  const Module& m = module();
  py::list grippers;
  grippers.append(m.gripper);
  run_paired(
      state, "cpp", [&] { benchmark::DoNotOptimize(plan_cloud_cpp(d, true).plan->best); }, "python",
      [&] {
        benchmark::DoNotOptimize(call_plan_cloud(m, grippers, m.weights, m.protocol).attr("best")["id"].ptr());
      });
}
BENCHMARK(BM_PlanCloudPaired)->Unit(benchmark::kMillisecond)->UseRealTime();
// Again after the module's calls: the process's heap is then as the module
// leaves it (glibc hands the model's large buffers back to the kernel at
// each call from then on), and the C++ call pays the same page faults.
BENCHMARK(BM_PlanCloudCpp)->Name("BM_PlanCloudCpp/after_python")->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace graspcell

int main(int argc, char** argv) {
  py::scoped_interpreter python;
  return graspcell::run_benchmarks(argc, argv);
}
