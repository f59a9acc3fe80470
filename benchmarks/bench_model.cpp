// Model stage timing on a demo-like synthetic cloud: the demo rig's view of
// the platform (3 mm offset), the demo box and cylinder and two more boxes,
// 0.5 mm depth noise, seed 1 (about 230k points).
#include <benchmark/benchmark.h>

#include "context.hpp"

#include "model/model.hpp"

#include "../tests/model/synthetic_cloud.hpp"
#include "allocator.hpp"

namespace {

const graspcell::PointCloud& cloud() {
  static const graspcell::PointCloud c = [] {
    graspcell::bench::keep_freed_heap();
    using graspcell::synthetic::Box;
    using graspcell::synthetic::Cylinder;
    graspcell::synthetic::SceneSpec spec;
    spec.platform_offset = 0.003;
    spec.seed = 1;
    spec.boxes = {Box{{-0.1, 0.05}, {0.06, 0.04, 0.05}, 0.0, 0.003},
                  Box{{0.05, 0.15}, {0.08, 0.05, 0.04}, 0.5, 0.003},
                  Box{{-0.15, -0.15}, {0.1, 0.08, 0.03}, 0.2, 0.003}};
    spec.cylinders = {Cylinder{{0.1, -0.05}, 0.03, 0.08, 0.003}};
    return graspcell::synthetic::make_cloud(spec);
  }();
  return c;
}

void BM_BuildModel(benchmark::State& state) {
  const graspcell::PointCloud& c = cloud();
  const graspcell::ModelParams params;
  size_t objects = 0, extrusions = 0;
  for (auto _ : state) {
    const graspcell::SurfaceModel model = graspcell::build_model(c, graspcell::Platform{}, {}, params, 42);
    objects = model.objects.size();
    extrusions = 0;
    for (const auto& o : model.objects) extrusions += o.extrusions.size();
    benchmark::DoNotOptimize(model.objects.data());
  }
  state.counters["points"] = static_cast<double>(c.points_W.size());
  state.counters["objects"] = static_cast<double>(objects);
  state.counters["extrusions"] = static_cast<double>(extrusions);
  state.SetLabel("seed=42 cloud_seed=1");
}
BENCHMARK(BM_BuildModel)->Unit(benchmark::kMillisecond);

}  // namespace

GRASPCELL_BENCHMARK_MAIN()
