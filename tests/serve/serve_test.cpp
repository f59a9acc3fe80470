// graspcell serve over real HTTP: a Service on a loopback port chosen by the
// OS, driven with httplib::Client (and a raw socket where a request must stay
// half-sent), on the demo scene's stereo pair as `graspcell render` writes it;
// every answer checked against docs/openapi.yaml.
#include <arpa/inet.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "../cli/cli_harness.hpp"
#include "openapi_check.hpp"
#include "core/version.hpp"
#include "io/io.hpp"
#include "loop/given_grasps.hpp"
#include "loop/loop.hpp"
#include "parsing/load.hpp"
#include "records/grasps.hpp"
#include "records/json.hpp"
#include "serve/service.hpp"
// After Eigen: httplib.h brings <resolv.h>, whose `_res` macro breaks Eigen's headers.
#include <httplib.h>

namespace graspcell {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kSource = GRASPCELL_SOURCE_DIR;

LoopInputs demo_inputs() {
  return load_loop_inputs(kSource / "scenes/demo.yaml", {}, kSource / "scenes/config/weights.yaml",
                          kSource / "scenes/config/lift_protocol.yaml");
}

/// The demo scene run to the plan in process (what `graspcell plan` runs),
/// its stereo pair and camera file as `graspcell render` writes them, and
/// its point cloud as `graspcell sense` writes cloud.ply with the plan the
/// loop makes of that file (what `graspcell plan --cloud` runs).
struct DemoPair {
  DemoPair() : dir(testing::make_temp_dir("serve")) {
    const LoopInputs in = demo_inputs();
    LoopRequest request;
    request.last = Stage::Plan;
    Loop loop;
    const LoopResult result = loop.run(in, request);
    plan = *result.plan;
    write_image(dir / "left.png", result.frame->left);
    write_image(dir / "right.png", result.frame->right);
    write_camera(dir / "camera.yaml", in.scene.rig);
    write_ply(dir / "cloud.ply", *result.cloud);
    left = testing::slurp(dir / "left.png");
    right = testing::slurp(dir / "right.png");
    camera = testing::slurp(dir / "camera.yaml");
    cloud = testing::slurp(dir / "cloud.ply");
    LoopGiven given;
    given.cloud = read_ply(dir / "cloud.ply");
    cloud_plan = *loop.run(in, request, std::move(given)).plan;
  }
  ~DemoPair() { fs::remove_all(dir); }
  DemoPair(const DemoPair&) = delete;
  DemoPair& operator=(const DemoPair&) = delete;

  fs::path dir;  ///< the files, removed at exit
  std::string left, right, camera, cloud;
  PlanResult plan, cloud_plan;
};

const DemoPair& demo_pair() {
  static const DemoPair pair;
  return pair;
}

/// A Service serving on its own thread until the test ends.
class TestServer {
 public:
  explicit TestServer(ServeOptions options = {}, LoopInputs cell = demo_inputs())
      : service_(with_port_zero(options), std::move(cell), log_) {
    port_ = service_.bind();
    thread_ = std::thread([this] { service_.serve(); });
  }
  ~TestServer() { stop(); }

  int port() const { return port_; }
  httplib::Client client() const { return httplib::Client("127.0.0.1", port_); }
  std::string log() const { return log_.str(); }

  /// Stops the service and waits until serve() has answered what it holds and returned.
  void stop() {
    service_.stop();
    if (thread_.joinable()) thread_.join();
  }

  /// GET /v1/health's body.
  json health() const {
    const auto res = client().Get("/v1/health");
    return res ? json::parse(res->body) : json();
  }

  /// Polls health until `field` equals `value` (at most 2000 polls, 5 ms apart); true if it did.
  bool wait_for(const std::string& field, int value) const {
    for (int i = 0; i < 2000; ++i) {
      if (health().value(field, -1) == value) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
  }

 private:
  static ServeOptions with_port_zero(ServeOptions o) {
    o.port = 0;
    return o;
  }
  std::ostringstream log_;
  Service service_;
  int port_ = 0;
  std::thread thread_;
};

/// The answer's body, failing the test unless docs/openapi.yaml documents
/// its status for `method route` and the body fits the schema there.
json documented(const std::string& method, const std::string& route, const httplib::Response& res) {
  static const testing::OpenApi api(kSource / "docs/openapi.yaml");
  const json body = json::parse(res.body);
  EXPECT_EQ(api.problems(method, route, res.status, body), "") << res.body.substr(0, 300);
  return body;
}

httplib::MultipartFormDataItems demo_form(const std::string& top_k = "5") {
  const DemoPair& p = demo_pair();
  return {{"left", p.left, "left.png", "image/png"},
          {"right", p.right, "right.png", "image/png"},
          {"camera", p.camera, "camera.yaml", "application/x-yaml"},
          {"top_k", top_k, "", ""}};
}

/// A POST /v1/plan of the demo pair on a raw socket, sent in two steps: the
/// headers and the body's first bytes at once, so that it is admitted and
/// waits for the rest; the rest on finish().
class HeldPlanRequest {
 public:
  explicit HeldPlanRequest(int port) : fd_(::socket(AF_INET, SOCK_STREAM, 0)) {
    const std::string boundary = "graspcellboundary";
    for (const auto& item : demo_form()) {
      body_ += "--" + boundary + "\r\nContent-Disposition: form-data; name=\"" + item.name + "\"";
      if (!item.filename.empty()) body_ += "; filename=\"" + item.filename + "\"";
      body_ += "\r\n\r\n" + item.content + "\r\n";
    }
    body_ += "--" + boundary + "--\r\n";
    const std::string headers = "POST /v1/plan HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n"
                                "Content-Type: multipart/form-data; boundary=" + boundary +
                                "\r\nContent-Length: " + std::to_string(body_.size()) + "\r\n\r\n";
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = htons(static_cast<std::uint16_t>(port));
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    sent_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0 &&
            send(headers + body_.substr(0, kFirst));
  }
  ~HeldPlanRequest() { ::close(fd_); }
  /// The first step went out.
  bool sent() const { return sent_; }
  /// Sends the rest of the body; everything the server answers until it closes.
  std::string finish() const {
    std::string all;
    if (!send(body_.substr(kFirst))) return all;
    char buffer[4096];
    for (ssize_t n; (n = ::recv(fd_, buffer, sizeof buffer, 0)) > 0;) all.append(buffer, static_cast<std::size_t>(n));
    return all;
  }

 private:
  static constexpr std::size_t kFirst = 100;  ///< body bytes of the first step
  bool send(const std::string& bytes) const {
    return ::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(bytes.size());
  }
  int fd_;
  std::string body_;
  bool sent_ = false;
};

TEST(Serve, HealthVersionAndGrippers) {
  TestServer server;
  auto client = server.client();
  const auto health = client.Get("/v1/health");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
  const json h = documented("get", "/v1/health", *health);
  EXPECT_EQ(h["status"], "ok");
  EXPECT_EQ(h["workers"], 1);
  EXPECT_EQ(h["capacity"], 5);  // 1 worker + a queue of 4 (the defaults)
  const auto version = client.Get("/v1/version");
  ASSERT_TRUE(version);
  const json v = documented("get", "/v1/version", *version);
  EXPECT_EQ(v["api"], "v1");
  EXPECT_EQ(v["graspcell"], std::string(graspcell::version()));
  EXPECT_EQ(v["revision"], std::string(git_revision()));
  const auto grippers = client.Get("/v1/grippers");
  ASSERT_TRUE(grippers);
  const json g = documented("get", "/v1/grippers", *grippers)["grippers"];
  ASSERT_EQ(g.size(), 1u);
  EXPECT_EQ(g[0]["name"], "two_one_flat");
  EXPECT_DOUBLE_EQ(g[0]["opening_max"].get<double>(), 0.10);
}

/// Expects `body` (a POST /v1/plan answer) to hold the top `k` of `plan`, the same numbers.
void expect_ranked_grasps(const json& body, const PlanResult& plan, int k) {
  const auto ranked = select_candidates(plan, ExecuteSelection{k, 0, false}, 0);
  ASSERT_EQ(body["grasps"].size(), ranked.size());
  ASSERT_TRUE(plan.best.has_value());
  EXPECT_EQ(body["best"], *plan.best);
  EXPECT_EQ(body["candidates"], plan.candidates.size());
  for (std::size_t i = 0; i < ranked.size(); ++i) {
    const json& g = body["grasps"][i];
    const Candidate& c = plan.candidates[static_cast<std::size_t>(ranked[i].first)];
    EXPECT_EQ(g["rank"], i + 1);
    EXPECT_EQ(g["id"], c.id);
    EXPECT_EQ(g["gripper"], c.grasp.gripper);
    // JSON doubles round-trip exactly: the same numbers, not merely close ones.
    EXPECT_EQ(g["score"].get<double>(), c.score);
    EXPECT_EQ(g["opening"].get<double>(), c.grasp.opening);
    for (int j = 0; j < 3; ++j) EXPECT_EQ(g["pose"]["position"][j].get<double>(), c.grasp.X_WG.translation()[j]);
    const Eigen::Quaterniond q(c.grasp.X_WG.linear());
    const json& o = g["pose"]["orientation"];  // [x, y, z, w]
    EXPECT_NEAR(std::abs(o[0].get<double>() * q.x() + o[1].get<double>() * q.y() + o[2].get<double>() * q.z() +
                         o[3].get<double>() * q.w()),
                1.0, 1e-12);
    EXPECT_TRUE(g["criteria"].is_object());
  }
}

TEST(Serve, PlanGivesTheLoopsRankedGrasps) {
  const DemoPair& pair = demo_pair();
  TestServer server;
  const auto res = server.client().Post("/v1/plan", demo_form("3"));
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body;
  const json body = documented("post", "/v1/plan", *res);
  expect_ranked_grasps(body, pair.plan, 3);
  EXPECT_EQ(body["model"]["objects"], 2);
  EXPECT_TRUE(body["timing_ms"].contains("stereo"));
  EXPECT_TRUE(body["timing_ms"].contains("plan"));
}

TEST(Serve, PlanOfACloudGivesThePlanOfThatCloud) {
  const DemoPair& pair = demo_pair();
  TestServer server;
  const httplib::MultipartFormDataItems form = {{"cloud", pair.cloud, "cloud.ply", "application/octet-stream"},
                                                {"top_k", "4", "", ""}};
  const auto res = server.client().Post("/v1/plan", form);
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body;
  const json body = documented("post", "/v1/plan", *res);
  expect_ranked_grasps(body, pair.cloud_plan, 4);
  EXPECT_FALSE(body["timing_ms"].contains("stereo"));
  EXPECT_GT(body["model"]["points"].get<std::size_t>(), 0u);

  // A cloud the PLY reader refuses: its message, the file named as uploaded.
  const auto bad = server.client().Post("/v1/plan", {{"cloud", "ply\nformat ascii 1.0\nend_header\n", "scan.ply", ""}});
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 400);
  EXPECT_EQ(documented("post", "/v1/plan", *bad)["error"].get<std::string>().rfind("scan.ply:", 0), 0u) << bad->body;
}

TEST(Serve, ThePythonClientPlansAndReportsErrors) {
  const DemoPair& pair = demo_pair();
  TestServer server;
  const std::string url = "http://127.0.0.1:" + std::to_string(server.port());
  const std::string client = (kSource / "tools/serve_client.py").string();
  const testing::Result r = testing::run({"python3", client, "--url", url, "plan", "--left", (pair.dir / "left.png").string(),
                                          "--right", (pair.dir / "right.png").string(), "--camera",
                                          (pair.dir / "camera.yaml").string(), "--top-k", "2"},
                                         pair.dir);
  if (r.status == 127) GTEST_SKIP() << "no python3";
  ASSERT_EQ(r.status, 0) << r.err;
  expect_ranked_grasps(json::parse(r.out), pair.plan, 2);
  const testing::Result bad = testing::run({"python3", client, "--url", url, "plan", "--left", (pair.dir / "left.png").string(),
                                            "--right", (pair.dir / "right.png").string(), "--camera",
                                            (pair.dir / "left.png").string()},
                                           pair.dir);
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.err.find("serve_client: HTTP 400: left.png: "), std::string::npos) << bad.err;
}

TEST(Serve, BadFilesAre400WithTheCommandLinesMessage) {
  TestServer server;
  auto client = server.client();
  // A weights file with an unknown key: the loader's FILE:LINE: KEY: text, the file named as uploaded.
  const fs::path bad = testing::make_temp_dir("serve_weights") / "weights.yaml";
  std::ofstream(bad) << "weights:\n  clearance: 1.0\n  no_such_criterion: 2.0\n";
  std::string expected;
  try {
    load_weights(bad);
  } catch (const InputError& e) {
    expected = InputError("weights.yaml", e.line(), e.key(), e.message()).what();
  }
  ASSERT_FALSE(expected.empty());
  auto form = demo_form();
  form.push_back({"weights", testing::slurp(bad), "weights.yaml", "application/x-yaml"});
  const auto res = client.Post("/v1/plan", form);
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 400);
  const json body = documented("post", "/v1/plan", *res);
  EXPECT_EQ(body["error"], expected);
  EXPECT_EQ(body["line"], 3);
  fs::remove_all(bad.parent_path());

  // A camera file that is not one.
  form = demo_form();
  form[2].content = "not: a camera\n";
  const auto camera = client.Post("/v1/plan", form);
  ASSERT_TRUE(camera);
  EXPECT_EQ(camera->status, 400);
  EXPECT_EQ(documented("post", "/v1/plan", *camera)["error"].get<std::string>().rfind("camera.yaml: ", 0), 0u) << camera->body;
}

TEST(Serve, MalformedRequestsAre400NamingTheField) {
  TestServer server;
  auto client = server.client();
  const auto field_of = [&](const httplib::MultipartFormDataItems& form) {
    const auto res = client.Post("/v1/plan", form);
    EXPECT_TRUE(res);
    EXPECT_EQ(res ? res->status : 0, 400);
    return res ? documented("post", "/v1/plan", *res)["field"] : json();
  };
  auto form = demo_form();
  form.erase(form.begin() + 2);
  EXPECT_EQ(field_of(form), "camera");
  EXPECT_EQ(field_of(demo_form("0")), "top_k");
  form = demo_form();
  form.push_back({"grippers", "no_such_gripper", "", ""});
  EXPECT_EQ(field_of(form), "grippers");
  form = demo_form();
  form[0].content = "GIF89a, not a PNG";
  EXPECT_EQ(field_of(form), "left");
  const auto not_multipart = client.Post("/v1/plan", "{}", "application/json");
  ASSERT_TRUE(not_multipart);
  EXPECT_EQ(not_multipart->status, 400);
  EXPECT_EQ(documented("post", "/v1/plan", *not_multipart)["field"], "Content-Type");
}

TEST(Serve, UnknownRouteIs404) {
  TestServer server;
  const auto res = server.client().Get("/v1/no_such_route");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 404);
  EXPECT_EQ(json::parse(res->body)["error"], "no such route: GET /v1/no_such_route");
}

TEST(Serve, TooLargeImagesAndBodiesAre413) {
  ServeOptions small_images;
  small_images.limits.max_image_pixels = 100 * 100;
  TestServer images(small_images);
  const auto image = images.client().Post("/v1/plan", demo_form());
  ASSERT_TRUE(image);
  EXPECT_EQ(image->status, 413);
  EXPECT_EQ(documented("post", "/v1/plan", *image)["field"], "left");

  ServeOptions small_bodies;
  small_bodies.max_body_bytes = 1000;
  TestServer bodies(small_bodies);
  const auto body = bodies.client().Post("/v1/plan", demo_form());
  ASSERT_TRUE(body);
  EXPECT_EQ(body->status, 413);
  documented("post", "/v1/plan", *body);
}

TEST(Serve, TokenIsRequiredWhenGiven) {
  const fs::path dir = testing::make_temp_dir("serve_token");
  std::ofstream(dir / "token") << "s3cret-token\n";
  ServeOptions options;
  options.token_file = dir / "token";
  TestServer server(options);
  auto client = server.client();
  const auto none = client.Get("/v1/health");
  ASSERT_TRUE(none);
  EXPECT_EQ(none->status, 401);
  EXPECT_EQ(none->get_header_value("WWW-Authenticate"), "Bearer");
  documented("get", "/v1/health", *none);
  const auto plan = client.Post("/v1/plan", demo_form());  // its body is read and dropped: the answer arrives
  ASSERT_TRUE(plan);
  EXPECT_EQ(plan->status, 401);
  documented("post", "/v1/plan", *plan);
  client.set_bearer_token_auth("s3cret-toke");
  const auto wrong = client.Get("/v1/health");
  ASSERT_TRUE(wrong);
  EXPECT_EQ(wrong->status, 401);
  client.set_bearer_token_auth("s3cret-token");
  const auto right = client.Get("/v1/health");
  ASSERT_TRUE(right);
  EXPECT_EQ(right->status, 200);
  fs::remove_all(dir);
}

TEST(Serve, FullIs429WithRetryAfter) {
  ServeOptions options;
  options.queue = 0;
  TestServer server(options);
  // A request admitted and half-sent holds the only place.
  const HeldPlanRequest held(server.port());
  ASSERT_TRUE(held.sent());
  ASSERT_TRUE(server.wait_for("admitted", 1));
  const auto busy = server.client().Post("/v1/plan", demo_form());
  ASSERT_TRUE(busy);
  EXPECT_EQ(busy->status, 429);
  EXPECT_EQ(busy->get_header_value("Retry-After"), "1");
  documented("post", "/v1/plan", *busy);
  // The held request, completed, is answered in full.
  const std::string answer = held.finish();
  EXPECT_EQ(answer.rfind("HTTP/1.1 200", 0), 0u) << answer.substr(0, 200);
}

TEST(Serve, PastTheDeadlineIs504) {
  ServeOptions options;
  options.deadline_s = 1e-6;  // over before any plan could be done
  TestServer server(options);
  const auto res = server.client().Post("/v1/plan", demo_form());
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 504);
  documented("post", "/v1/plan", *res);
}

TEST(Serve, PastTheDeadlineTheRunningWorkIsCancelled) {
  // One worker and one place in the queue. A lifts every accepted grasp of
  // the demo plan, each judged on 200 perturbed trials: minutes of work,
  // many times the deadline. Past its deadline it is cancelled, so B, a
  // plan posted after A's 504, runs at once and is answered within its own
  // deadline; without the cancellation B would wait for all of A's trials
  // and get a 504 too.
  const DemoPair& pair = demo_pair();
  const fs::path grasps = pair.dir / "all_grasps.json";
  std::ofstream(grasps) << to_json(grasps_record(pair.plan, demo_inputs().grippers)).dump();
  ServeOptions options;
  options.queue = 1;
  options.deadline_s = 4;
  LoopInputs cell = demo_inputs();
  cell.protocol.verdict.min_trials = cell.protocol.verdict.max_trials = 200;
  TestServer server(options, cell);
  const httplib::MultipartFormDataItems form = {
      {"scene", testing::slurp(kSource / "scenes/demo.yaml"), "demo.yaml", "application/x-yaml"},
      {"grasps", testing::slurp(grasps), "grasps.json", "application/json"}};
  std::optional<httplib::Response> a;
  std::thread client_a([&] {
    if (const auto res = server.client().Post("/v1/execute", form)) a = *res;
  });
  EXPECT_TRUE(server.wait_for("running", 1)) << "A runs on the worker before its deadline";
  client_a.join();
  ASSERT_TRUE(a);
  EXPECT_EQ(a->status, 504);
  documented("post", "/v1/execute", *a);
  const auto b = server.client().Post("/v1/plan", demo_form());
  ASSERT_TRUE(b);
  EXPECT_EQ(b->status, 200) << b->body.substr(0, 300);
  EXPECT_TRUE(server.wait_for("admitted", 0));
}

TEST(Serve, ExecuteLiftsTheGivenGraspsAsTheLoopDoes) {
  // The demo plan's grasps.json and the demo scene file, posted; the same
  // grasps lifted in process (what `graspcell execute --grasps` runs).
  const DemoPair& pair = demo_pair();
  const LoopInputs in = demo_inputs();
  const fs::path grasps = pair.dir / "grasps.json";
  std::ofstream(grasps) << to_json(grasps_record(pair.plan, in.grippers)).dump();
  LoopGiven given;
  given.grasps = read_given_grasps(grasps, in.grippers, 2);
  LoopRequest request;
  request.last = Stage::Execute;
  const LoopResult expected = Loop().run(in, request, std::move(given));
  ASSERT_EQ(expected.trials.size(), 2u);

  TestServer server;
  const httplib::MultipartFormDataItems form = {
      {"scene", testing::slurp(kSource / "scenes/demo.yaml"), "demo.yaml", "application/x-yaml"},
      {"grasps", testing::slurp(grasps), "grasps.json", "application/json"},
      {"top", "2", "", ""}};
  const auto res = server.client().Post("/v1/execute", form);
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body;
  const json body = documented("post", "/v1/execute", *res);
  ASSERT_EQ(body["trials"].size(), 2u);
  int lifted = 0;
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(body["trials"][i], to_json(trial_row(static_cast<int>(i), expected.trials[i], false))) << i;
    lifted += expected.trials[i].outcome.success ? 1 : 0;
  }
  EXPECT_EQ(body["lifted"], lifted);
  EXPECT_EQ(body["trials"][0]["candidate"], *pair.plan.best);
  EXPECT_GT(lifted, 0);  // the demo's best grasp lifts its box
}

TEST(Serve, ExecuteOfAnExperimentsSceneIsThatOfItsWrittenSceneFile) {
  // The scene files `graspcell experiment` writes for smoke.yaml's generated
  // scenes: run on a copy of it without its scene file, executing one
  // candidate (what it generates depends only on its seed, `generated:` and
  // grippers, all kept). Each written file posted, and the scene posted by
  // id (and by index): the same trial rows.
  const fs::path dir = testing::make_temp_dir("serve_experiment");
  YAML::Node smoke = YAML::LoadFile((kSource / "scenes/experiments/smoke.yaml").string());
  smoke.remove("scenes");
  smoke["grippers"][0] = (kSource / "scenes/experiments" / smoke["grippers"][0].as<std::string>()).string();
  smoke["execute"]["top"] = 1;
  smoke["execute"]["sample"] = 0;
  std::ofstream(dir / "generated_only.yaml") << YAML::Dump(smoke);
  const testing::Result run =
      testing::run_graspcell("experiment " + (dir / "generated_only.yaml").string() + " --out " + (dir / "run").string(), dir);
  ASSERT_EQ(run.status, 0) << run.err;
  LoopInputs cell = demo_inputs();
  cell.protocol.verdict.max_trials = 0;  // the nominal trials suffice to compare
  TestServer server({}, cell);
  // Each written scene's own plan (in process), its best two grasps posted.
  const auto planned = [&](const std::string& id) {
    const LoopInputs in = load_loop_inputs(dir / "run/scenes" / (id + ".yaml"), {}, kSource / "scenes/config/weights.yaml",
                                           kSource / "scenes/config/lift_protocol.yaml");
    LoopRequest request;
    request.last = Stage::Plan;
    return to_json(grasps_record(*Loop().run(in, request).plan, in.grippers)).dump();
  };
  const auto execute = [&](const httplib::MultipartFormDataItems& scene, const std::string& grasps) {
    httplib::MultipartFormDataItems form = scene;
    form.push_back({"grasps", grasps, "grasps.json", "application/json"});
    form.push_back({"top", "2", "", ""});
    const auto res = server.client().Post("/v1/execute", form);
    EXPECT_TRUE(res);
    if (!res) return json();
    EXPECT_EQ(res->status, 200) << res->body.substr(0, 300);
    return documented("post", "/v1/execute", *res);
  };
  const std::string grasps_zero = planned("gen-000000"), grasps_one = planned("gen-000001");
  const json zero =
      execute({{"scene", testing::slurp(dir / "run/scenes/gen-000000.yaml"), "gen-000000.yaml", ""}}, grasps_zero);
  const json one =
      execute({{"scene", testing::slurp(dir / "run/scenes/gen-000001.yaml"), "gen-000001.yaml", ""}}, grasps_one);
  ASSERT_EQ(zero["trials"].size(), 2u);
  ASSERT_EQ(one["trials"].size(), 2u);
  EXPECT_GT(zero["lifted"].get<int>() + one["lifted"].get<int>(), 0) << "planned grasps lift in those scenes";
  const json by_id_zero = execute({{"experiment", "smoke.yaml", "", ""}, {"scene", "gen-000000", "", ""}}, grasps_zero);
  const json by_id_one = execute({{"experiment", "smoke.yaml", "", ""}, {"scene", "gen-000001", "", ""}}, grasps_one);
  const json by_index = execute({{"experiment", "smoke.yaml", "", ""}, {"scene", "2", "", ""}}, grasps_one);
  EXPECT_EQ(by_id_zero["trials"], zero["trials"]);
  EXPECT_EQ(by_id_one["trials"], one["trials"]);
  EXPECT_EQ(by_index["trials"], one["trials"]) << "smoke.yaml's scenes in order: demo, gen-000000, gen-000001";
  const std::string grasps = "px,py,pz,ax,ay,az,bx,by,bz,width,gripper\n0,0,0.03,0,0,-1,0,1,0,0.08,two_one_flat\n";
  const auto bad = [&](const std::string& experiment, const std::string& scene) {
    const auto res = server.client().Post(
        "/v1/execute", {{"experiment", experiment, "", ""}, {"scene", scene, "", ""}, {"grasps", grasps, "g.csv", ""}});
    EXPECT_TRUE(res);
    EXPECT_EQ(res ? res->status : 0, 400);
    return res ? documented("post", "/v1/execute", *res)["field"] : json();
  };
  EXPECT_EQ(bad("smoke.yaml", "gen-000002"), "scene");
  EXPECT_EQ(bad("../demo.yaml", "demo"), "experiment");
  EXPECT_EQ(bad("no_such.yaml", "demo"), "experiment");
  fs::remove_all(dir);
}

TEST(Serve, ExecuteBadInputIs400NamingThePartLineAndKey) {
  TestServer server;
  const std::string scene = testing::slurp(kSource / "scenes/demo.yaml");
  const auto post = [&](const httplib::MultipartFormDataItems& form) {
    const auto res = server.client().Post("/v1/execute", form);
    EXPECT_TRUE(res);
    return res ? documented("post", "/v1/execute", *res) : json();
  };
  EXPECT_EQ(post({{"scene", scene, "demo.yaml", ""}})["field"], "grasps");  // missing
  const json csv = post({{"scene", scene, "demo.yaml", ""},
                         {"grasps", "px,py,pz,ax,ay,az,bx,by,bz,width,gripper\n0,0,0.1,0,0,-1,0,1,0,0.05,nope\n",
                          "mine.csv", "text/csv"}});
  EXPECT_EQ(csv["field"], "gripper");
  EXPECT_EQ(csv["line"], 2);
  EXPECT_NE(csv["error"].get<std::string>().find("mine.csv:2"), std::string::npos) << csv;
  const json bad_scene = post({{"scene", "name: [", "bad.yaml", ""}, {"grasps", "{}", "g.json", ""}});
  EXPECT_NE(bad_scene["error"].get<std::string>().find("bad.yaml"), std::string::npos) << bad_scene;
}

TEST(Serve, StopAnswersTheRequestInFlight) {
  TestServer server;
  const HeldPlanRequest in_flight(server.port());
  ASSERT_TRUE(in_flight.sent());
  ASSERT_TRUE(server.wait_for("admitted", 1));
  std::thread stopper([&] { server.stop(); });
  // Stopping does not drop it: the rest of its body is read and the plan answered.
  const std::string answer = in_flight.finish();
  stopper.join();
  EXPECT_EQ(answer.rfind("HTTP/1.1 200", 0), 0u) << answer.substr(0, 200);
  EXPECT_NE(answer.find("\"grasps\""), std::string::npos);
}

TEST(Serve, OneAccessLogLinePerRequest) {
  TestServer server;
  server.client().Get("/v1/health");
  server.client().Get("/v1/no_such_route");
  server.stop();
  std::istringstream lines(server.log());
  std::vector<json> rows;
  for (std::string line; std::getline(lines, line);) rows.push_back(json::parse(line));
  ASSERT_EQ(rows.size(), 2u);
  // A line is written once its answer is sent: by id, not in file order.
  std::sort(rows.begin(), rows.end(), [](const json& a, const json& b) { return a["id"] < b["id"]; });
  EXPECT_EQ(rows[0]["route"], "/v1/health");
  EXPECT_EQ(rows[0]["status"], 200);
  EXPECT_EQ(rows[1]["status"], 404);
  EXPECT_NE(rows[0]["id"], rows[1]["id"]);
  EXPECT_TRUE(rows[1]["ms"].is_number());
}

TEST(OpenApiCheck, FindsWhatDoesNotFit) {
  const testing::OpenApi api(kSource / "docs/openapi.yaml");
  const json ok = {{"status", "ok"}, {"workers", 1}, {"capacity", 5}, {"admitted", 0}, {"running", 0}};
  EXPECT_EQ(api.problems("get", "/v1/health", 200, ok), "");
  json wrong = ok;
  wrong["status"] = "sleepy";
  wrong.erase("running");
  wrong["workers"] = 1.5;
  const std::string problems = api.problems("get", "/v1/health", 200, wrong);
  EXPECT_NE(problems.find("body.status"), std::string::npos) << problems;
  EXPECT_NE(problems.find("'running'"), std::string::npos) << problems;
  EXPECT_NE(problems.find("body.workers"), std::string::npos) << problems;
  EXPECT_NE(api.problems("get", "/v1/health", 418, ok), "");
  EXPECT_NE(api.problems("post", "/v1/plan", 400, {{"error", "x"}, {"field", nullptr}}), "");  // no `line`
}

TEST(ServeOptions, ListenAndLoopback) {
  ServeOptions o;
  set_listen(o, "[::1]:0");
  EXPECT_EQ(o.host, "::1");
  EXPECT_EQ(o.port, 0);
  EXPECT_TRUE(is_loopback("127.0.0.2"));
  EXPECT_TRUE(is_loopback("localhost"));
  EXPECT_FALSE(is_loopback("0.0.0.0"));
  EXPECT_FALSE(is_loopback("192.0.2.1"));
  EXPECT_THROW(set_listen(o, "127.0.0.1"), InputError);
  EXPECT_THROW(set_listen(o, "127.0.0.1:70000"), InputError);
  o.host = "0.0.0.0";
  EXPECT_THROW(validate(o), InputError);
  o.token_file = "token";
  EXPECT_NO_THROW(validate(o));
}

}  // namespace
}  // namespace graspcell
