/// Render-stage benchmarks: one stereo pair plus ground truth per iteration,
/// 640x480, with a Renderer reused across iterations (as the pipeline does).
/// Run: bench_render --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "context.hpp"

#include <cmath>

#include "parsing/load.hpp"
#include "render/render.hpp"

namespace graspcell {
namespace {

/// The shipped demo scene, as `graspcell run scenes/demo.yaml` loads it.
Scene demo_scene() { return load_scene(std::filesystem::path(GRASPCELL_SOURCE_DIR) / "scenes/demo.yaml"); }

/// A UV sphere of radius r with `rings` x `sectors` quads (2 triangles each).
TriangleMesh sphere_mesh(double r, int rings, int sectors) {
  TriangleMesh m;
  for (int i = 0; i <= rings; ++i) {
    const double theta = M_PI * i / rings;
    for (int j = 0; j < sectors; ++j) {
      const double phi = 2.0 * M_PI * j / sectors;
      m.vertices.emplace_back(r * std::sin(theta) * std::cos(phi), r * std::sin(theta) * std::sin(phi),
                              r * std::cos(theta));
    }
  }
  for (int i = 0; i < rings; ++i) {
    for (int j = 0; j < sectors; ++j) {
      const int a = i * sectors + j, b = i * sectors + (j + 1) % sectors;
      const int c = a + sectors, d = b + sectors;
      m.triangles.emplace_back(a, c, b);
      m.triangles.emplace_back(b, c, d);
    }
  }
  return m;
}

void run(benchmark::State& state, const Scene& scene) {
  Renderer renderer(scene.rig.width, scene.rig.height);
  std::vector<Eigen::Isometry3d> poses;
  for (const ObjectSpec& o : scene.objects) poses.push_back(o.X_WO);
  renderer.render(scene, poses);  // first frame compiles llvmpipe's pipeline
  for (auto _ : state) {
    StereoFrame f = renderer.render(scene, poses);
    benchmark::DoNotOptimize(f.left.data);
  }
  state.counters["seed"] = static_cast<double>(scene.seed);
}

void BM_RenderDemoPair(benchmark::State& state) { run(state, demo_scene()); }
BENCHMARK(BM_RenderDemoPair)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RenderMesh100k(benchmark::State& state) {
  Scene scene = demo_scene();
  ObjectSpec sphere;
  sphere.shape.kind = ShapeKind::Mesh;
  sphere.shape.mesh = sphere_mesh(0.05, 224, 224);  // 100,352 triangles
  sphere.X_WO.translation() = Eigen::Vector3d(0.0, 0.1, 0.05);
  sphere.texture.seed = 4;
  scene.objects.push_back(sphere);
  state.counters["triangles"] = static_cast<double>(sphere.shape.mesh.triangles.size());
  run(state, scene);
}
BENCHMARK(BM_RenderMesh100k)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace graspcell

GRASPCELL_BENCHMARK_MAIN()
