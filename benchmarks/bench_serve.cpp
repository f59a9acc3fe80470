/// graspcell serve's overhead over calling the loop in process, on the demo
/// scene's stereo pair (rendered once, outside the timed loops):
/// BM_PlanInProcess runs the loop from the decoded frame to the plan, as a
/// front end in the same process would; BM_PlanOverHttp posts the pair's
/// PNGs and camera file to a Service on 127.0.0.1 (port chosen by the OS,
/// one worker) and reads the answer. Their difference is what the service
/// adds: the HTTP exchange, the multipart body, the PNG decoding, the camera
/// file, the answer's JSON. Wall time (UseRealTime): the work runs on the
/// server's threads.
#include <benchmark/benchmark.h>

#include "context.hpp"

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

/// The demo scene's rendered pair, as frames and as the files a client posts.
struct Pair {
  LoopInputs inputs = demo_inputs();
  StereoFrame frame;
  std::string left_png, right_png, camera_yaml;
};

const Pair& pair() {
  static const Pair p = [] {
    Pair q;
    LoopRequest request;
    request.last = Stage::Render;
    request.ground_truth = false;
    q.frame = *Loop().run(q.inputs, request).frame;
    std::vector<uchar> bytes;
    cv::imencode(".png", q.frame.left, bytes);
    q.left_png.assign(bytes.begin(), bytes.end());
    cv::imencode(".png", q.frame.right, bytes);
    q.right_png.assign(bytes.begin(), bytes.end());
    const std::filesystem::path camera = std::filesystem::temp_directory_path() / "graspcell_bench_serve_camera.yaml";
    write_camera(camera, q.inputs.scene.rig);
    std::ifstream in(camera, std::ios::binary);
    q.camera_yaml.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    std::filesystem::remove(camera);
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
BENCHMARK(BM_PlanInProcess)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PlanOverHttp(benchmark::State& state) {
  const Pair& p = pair();
  ServeOptions options;
  options.port = 0;
  std::ostringstream log;
  Service service(options, demo_inputs(), log);
  const int port = service.bind();
  std::thread server([&] { service.serve(); });
  httplib::Client client("127.0.0.1", port);
  const httplib::MultipartFormDataItems form = {{"left", p.left_png, "left.png", "image/png"},
                                                {"right", p.right_png, "right.png", "image/png"},
                                                {"camera", p.camera_yaml, "camera.yaml", ""}};
  for (auto _ : state) {
    const auto res = client.Post("/v1/plan", form);
    if (!res || res->status != 200) state.SkipWithError("POST /v1/plan failed");
  }
  service.stop();
  server.join();
}
BENCHMARK(BM_PlanOverHttp)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace graspcell

GRASPCELL_BENCHMARK_MAIN()
