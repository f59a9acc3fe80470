// `graspcell serve` as a process: it prints the port it listens on, answers,
// and SIGTERM ends it with status 0; a non-loopback address without a token
// is refused with status 2.
#include <signal.h>

#include <chrono>
#include <thread>

#include <gtest/gtest.h>
#include <httplib.h>

#include "../cli/cli_harness.hpp"

namespace graspcell {
namespace {
namespace fs = std::filesystem;

TEST(ServeCommand, PrintsItsPortAnswersAndEndsOnSigtermWithZero) {
  const fs::path dir = testing::make_temp_dir("serve_command");
  testing::Child child = testing::spawn_graspcell({"serve", "--listen", "127.0.0.1:0"}, dir / "out", dir / "err");
  std::string line;
  for (int i = 0; i < 1000 && line.find('\n') == std::string::npos && child.running(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    line = testing::slurp(dir / "out");
  }
  const std::string prefix = "listening on 127.0.0.1:";
  ASSERT_EQ(line.rfind(prefix, 0), 0u) << line << testing::slurp(dir / "err");
  const int port = std::stoi(line.substr(prefix.size()));
  httplib::Client client("127.0.0.1", port);
  const auto health = client.Get("/v1/health");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
  child.kill(SIGTERM);
  EXPECT_EQ(child.wait(), 0);
  // The access log: one JSON line for the one request.
  EXPECT_NE(testing::slurp(dir / "err").find("\"route\":\"/v1/health\""), std::string::npos);
  fs::remove_all(dir);
}

TEST(ServeCommand, NonLoopbackWithoutTokenIsExitTwo) {
  const fs::path dir = testing::make_temp_dir("serve_command");
  const testing::Result r = testing::run_graspcell("serve --listen 0.0.0.0:0", dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--listen: '0.0.0.0' is not a loopback address"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace graspcell
