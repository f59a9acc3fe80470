/// graspcell serve's overhead over calling the loop in process, on the demo
/// scene's stereo pair (rendered once, outside the timed loops):
/// BM_PlanInProcessFromFiles reads the pair's PNGs and camera file from disk
/// and runs the loop to the plan, as `graspcell plan` does from the files a
/// render wrote (the like-for-like baseline: the service decodes the same
/// PNGs and reads the same camera file); BM_PlanInProcess runs the loop from
/// the decoded frame alone; BM_PlanOverHttp posts the PNGs and camera file
/// to a Service on 127.0.0.1 (port chosen by the OS, one worker) and reads
/// the answer; BM_ExchangeOverHttp posts the same body refused once read
/// (the HTTP exchange and multipart parsing alone, client side included).
/// BM_PlanOverHttp minus BM_PlanInProcessFromFiles is what the service
/// adds: the exchange, the camera file parsed, the answer's JSON;
/// BM_PlanPaired alternates the two in one loop, so that the host's drift
/// falls on both (docs/serve.md, "Paired"). Time
/// is wall time (UseRealTime: the work runs on the server's threads), CPU
/// the whole process's (MeasureProcessCPUTime: client, server and loop
/// threads), which depends far less on other load of the machine. Every
/// benchmark runs with the service's allocator setting (keep_freed_memory).
#include <benchmark/benchmark.h>

#include "context.hpp"
#include "paired.hpp"

#include <fstream>
#include <iterator>
#include <sstream>
#include <thread>

#include "io/io.hpp"
#include "loop/loop.hpp"
#include "serve/service.hpp"
// After Eigen: httplib.h brings <resolv.h>, whose `_res` macro breaks Eigen's headers.
#include <httplib.h>
#include <opencv2/imgcodecs.hpp>

namespace graspcell {
namespace {

const std::filesystem::path kSource = GRASPCELL_SOURCE_DIR;

LoopInputs demo_inputs() {
  return load_loop_inputs(kSource / "scenes/demo.yaml", {}, kSource / "scenes/config/weights.yaml",
                          kSource / "scenes/config/lift_protocol.yaml");
}

/// The demo scene's rendered pair, as frames, as the files a client posts
/// and as files on disk (removed at exit).
struct Pair {
  LoopInputs inputs = demo_inputs();
  StereoFrame frame;
  std::string left_png, right_png, camera_yaml;
  std::filesystem::path dir = std::filesystem::temp_directory_path() / "graspcell_bench_serve";
  ~Pair() { std::filesystem::remove_all(dir); }
};

const Pair& pair() {
  static const Pair p = [] {
    Pair q;
    LoopRequest request;
    request.last = Stage::Render;
    request.ground_truth = false;
    q.frame = *Loop().run(q.inputs, request).frame;
    std::filesystem::create_directories(q.dir);
    write_image(q.dir / "left.png", q.frame.left);
    write_image(q.dir / "right.png", q.frame.right);
    write_camera(q.dir / "camera.yaml", q.inputs.scene.rig);
    const auto slurp = [](const std::filesystem::path& file) {
      std::ifstream in(file, std::ios::binary);
      return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    };
    q.left_png = slurp(q.dir / "left.png");
    q.right_png = slurp(q.dir / "right.png");
    q.camera_yaml = slurp(q.dir / "camera.yaml");
    return q;
  }();
  return p;
}

void BM_PlanInProcess(benchmark::State& state) {
  const Pair& p = pair();
  Loop loop;
  LoopRequest request;
  request.last = Stage::Plan;
  for (auto _ : state) {
    LoopGiven given;
    given.frame = p.frame;
    benchmark::DoNotOptimize(loop.run(p.inputs, request, std::move(given)).plan->best);
  }
}
BENCHMARK(BM_PlanInProcess)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

/// The loop to the plan from the pair's files on disk, as `graspcell plan`
/// runs it from what a render wrote (`inputs`' rig is read from camera.yaml).
LoopResult plan_from_files(Loop& loop, LoopInputs& inputs) {
  const Pair& p = pair();
  LoopRequest request;
  request.last = Stage::Plan;
  inputs.scene.rig = read_camera(p.dir / "camera.yaml");
  LoopGiven given;
  given.frame = StereoFrame{};
  given.frame->left = read_image(p.dir / "left.png");
  given.frame->right = read_image(p.dir / "right.png");
  return loop.run(inputs, request, std::move(given));
}

void BM_PlanInProcessFromFiles(benchmark::State& state) {
  Loop loop;
  LoopInputs inputs = pair().inputs;
  for (auto _ : state) benchmark::DoNotOptimize(plan_from_files(loop, inputs).plan->best);
}
BENCHMARK(BM_PlanInProcessFromFiles)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

/// A Service on loopback (port chosen by the OS, one worker) serving on its
/// own thread for as long as it lives, and a client of it.
struct LiveService {
  std::ostringstream log;
  Service service;
  httplib::Client client;
  std::thread server;
  LiveService() : service(options(), demo_inputs(), log), client("127.0.0.1", service.bind()) {
    server = std::thread([this] { service.serve(); });
  }
  ~LiveService() {
    service.stop();
    server.join();
  }
  static ServeOptions options() {
    ServeOptions o;
    o.port = 0;
    return o;
  }
};

/// The pair's parts as a client posts them, and `extra` parts.
httplib::MultipartFormDataItems pair_form(const httplib::MultipartFormDataItems& extra = {}) {
  const Pair& p = pair();
  httplib::MultipartFormDataItems form = {{"left", p.left_png, "left.png", "image/png"},
                                          {"right", p.right_png, "right.png", "image/png"},
                                          {"camera", p.camera_yaml, "camera.yaml", ""}};
  form.insert(form.end(), extra.begin(), extra.end());
  return form;
}

/// Posts the pair (and `extra` parts) to a Service on loopback for every
/// iteration; each answer must have `status`.
void post_pair(benchmark::State& state, const httplib::MultipartFormDataItems& extra, int status) {
  LiveService live;
  const httplib::MultipartFormDataItems form = pair_form(extra);
  for (auto _ : state) {
    const auto res = live.client.Post("/v1/plan", form);
    if (!res || res->status != status) state.SkipWithError("POST /v1/plan: unexpected answer");
  }
}

void BM_PlanOverHttp(benchmark::State& state) { post_pair(state, {}, 200); }
BENCHMARK(BM_PlanOverHttp)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

/// The exchange alone: the same body with `top_k=0`, refused (400) once read
/// and decoded, before any image decoding, camera file or loop.
void BM_ExchangeOverHttp(benchmark::State& state) { post_pair(state, {{"top_k", "0", "", ""}}, 400); }
BENCHMARK(BM_ExchangeOverHttp)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

/// BM_PlanInProcessFromFiles's call and BM_PlanOverHttp's request alternated
/// within one timed loop (paired.hpp): counters in_process_ms, http_ms,
/// overhead_pct (wall) and cpu_overhead_pct (the process's CPU time: client,
/// server and loop threads). The repetitions' spread is their interval.
void BM_PlanPaired(benchmark::State& state) {
  const Pair& p = pair();
  LiveService live;
  const httplib::MultipartFormDataItems form = pair_form();
  Loop loop;
  LoopInputs inputs = p.inputs;
  run_paired(
      state, "in_process", [&] { benchmark::DoNotOptimize(plan_from_files(loop, inputs).plan->best); }, "http",
      [&] {
        const auto res = live.client.Post("/v1/plan", form);
        if (!res || res->status != 200) state.SkipWithError("POST /v1/plan: unexpected answer");
      });
}
BENCHMARK(BM_PlanPaired)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace graspcell

// Every benchmark runs with the allocator setting the service makes
// (keep_freed_memory), in process too, so that they compare like for like.
int main(int argc, char** argv) {
  graspcell::keep_freed_memory();
  return graspcell::run_benchmarks(argc, argv);
}
