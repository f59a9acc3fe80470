#include "cli/serve_command.hpp"

#include <pthread.h>
#include <signal.h>

#include <iostream>
#include <memory>
#include <thread>

#include "loop/loop.hpp"
#include "serve/service.hpp"

namespace graspcell {
namespace fs = std::filesystem;

namespace {

/// What `graspcell serve` was asked to do.
struct ServeCommand {
  std::string listen = "127.0.0.1:8470";
  ServeOptions options;
  fs::path scene;                   ///< the workcell: platform, obstacles, sensor and model settings, grippers
  std::vector<fs::path> grippers;   ///< overrides the scene's grippers
  fs::path weights;
  fs::path protocol;
};

void run_serve(ServeCommand& command) {
  // SIGINT and SIGTERM are taken by one thread with sigwait: blocked first,
  // before any thread starts (every thread inherits the mask); one that
  // comes while the inputs load waits for that thread.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  set_listen(command.options, command.listen);
  validate(command.options);
  const LoopInputs cell = load_loop_inputs(command.scene, command.grippers, command.weights, command.protocol);
  Service service(command.options, cell, std::cerr);
  const int port = service.bind();
  const bool v6 = command.options.host.find(':') != std::string::npos;
  std::cout << "listening on " << (v6 ? "[" + command.options.host + "]" : command.options.host) << ":" << port
            << std::endl;
  std::thread waiter([&] {
    int signal = 0;
    sigwait(&stop_signals, &signal);
    service.stop();
  });
  service.serve();
  // serve() ends on stop() alone, so the waiter has returned or is returning.
  waiter.join();
}

}  // namespace

void add_serve_command(CLI::App& app, std::function<void()>& run_command, const fs::path& data) {
  auto command = std::make_shared<ServeCommand>();
  command->scene = data / "scenes/demo.yaml";
  command->weights = data / "scenes/config/weights.yaml";
  command->protocol = data / "scenes/config/lift_protocol.yaml";
  CLI::App* sub = app.add_subcommand(
      "serve", "The planner as an HTTP/1.1 + JSON service for a workcell (docs/serve.md): POST /v1/plan a stereo pair");
  ServeOptions& o = command->options;
  sub->add_option("--listen", command->listen,
                  "HOST:PORT to listen on; port 0: the OS chooses (printed: 'listening on HOST:PORT'). "
                  "A host other than loopback needs --token-file")
      ->capture_default_str();
  sub->add_option("--workers", o.workers, "Plans run at once, each on its own thread")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--queue", o.queue, "Requests admitted beyond the busy workers; more get 429")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--deadline", o.deadline_s, "Seconds from admission to the answer; later gets 504")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--token-file", o.token_file, "File whose first line is the bearer token every request must carry")
      ->check(CLI::ExistingFile);
  sub->add_option("--scene", command->scene,
                  "The workcell: platform, obstacles, sensor and model settings, grippers (its objects are not used)")
      ->capture_default_str();
  sub->add_option("--gripper", command->grippers, "Gripper file (repeatable; default: the scene's grippers)");
  sub->add_option("--weights", command->weights, "Criteria weights file: the default of every request")
      ->capture_default_str();
  sub->add_option("--protocol", command->protocol, "Lift protocol file (the plan checks its approach path)")
      ->capture_default_str();
  sub->callback([command, &run_command] { run_command = [command] { run_serve(*command); }; });
}

}  // namespace graspcell
