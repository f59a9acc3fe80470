#include "cli/experiment_command.hpp"

#include <signal.h>
#include <stdlib.h>

#include <atomic>
#include <csignal>
#include <iostream>
#include <memory>
#include <string>

#include "experiment/experiment.hpp"

namespace graspcell {
namespace fs = std::filesystem;

namespace {

/// Set by SIGINT/SIGTERM during an experiment: the signal's number.
std::atomic<int> g_stop_signal{0};

extern "C" void on_stop_signal(int sig) {
  g_stop_signal.store(sig);
  // A second signal ends the process at once (finished rows are safe on disk).
  std::signal(sig, SIG_DFL);
}

/// SIGINT/SIGTERM handlers for the experiment's lifetime: the first signal
/// asks the run to stop after the scenes in flight (ExperimentRequest::stop_signal).
class StopSignals {
 public:
  StopSignals() {
    g_stop_signal.store(0);
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

/// Runs the experiment with the process-wide settings a batch run wants.
int run_experiment_process(ExperimentRequest request) {
  // Each scene runs single-threaded; --jobs is the parallelism. llvmpipe reads
  // LP_NUM_THREADS when its first context is made (a user's value is kept).
  setenv("LP_NUM_THREADS", "1", 0);
  const StopSignals signals;
  request.stop_signal = &g_stop_signal;
  return run_experiment(request, std::cout, std::cerr);
}

}  // namespace

void add_experiment_commands(CLI::App& app, std::function<void()>& run_command, int& exit_status) {
  auto request = std::make_shared<ExperimentRequest>();
  auto shard = std::make_shared<std::string>();
  CLI::App* sub = app.add_subcommand(
      "experiment",
      "Run every scene of an experiment file (render, stereo, model, plan, execute the chosen candidates) in "
      "parallel: DIR/results.jsonl, one row per lift trial (docs/experiments.md)");
  sub->add_option("experiment", request->experiment, "Experiment file (YAML, docs/experiments.md)")->required();
  sub->add_option("--out", request->out, "Output directory: results.jsonl, experiment.json, scenes/")->required();
  sub->add_option("--jobs", request->jobs, "Scene worker threads (rows do not depend on it)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--shard", *shard, "Run only part i of N (0-based): the scenes j with j % N == i");
  sub->add_flag("--resume", request->resume, "Finish an interrupted run in DIR: finished scenes are kept");
  sub->add_flag_callback("--no-timing", [request] { request->timing = false; },
                         "Omit wall_ms and timing_ms, so rows are byte-identical between runs");
  sub->add_option("--mesh-dir", request->mesh_dir, "Use this mesh directory for every generated.mesh_dirs entry");
  sub->add_option("--weights", request->weights,
                  "Criteria weights file in place of the experiment's `weights:` (e.g. calibrated weights on validation)");
  sub->add_option("--ranker", request->ranker,
                  "Rank by this success model (`graspcell calibrate --ranker-out`) instead of the weighted sum; the "
                  "weights still eliminate (docs/calibration.md, Fitted ranker)");
  sub->add_option("--protocol", request->protocol,
                  "Lift protocol file (and settle) in place of the experiment's `protocol:` (docs/formats.md)");
  sub->callback([request, shard, &run_command, &exit_status] {
    if (!shard->empty()) {
      const auto slash = shard->find('/');
      std::size_t used_i = 0, used_n = 0;
      try {
        if (slash == std::string::npos) throw std::invalid_argument("no /");
        request->shard_index = std::stoi(shard->substr(0, slash), &used_i);
        request->shard_count = std::stoi(shard->substr(slash + 1), &used_n);
        if (used_i != slash || used_n != shard->size() - slash - 1) throw std::invalid_argument("trailing");
      } catch (const std::exception&) {
        throw CLI::ValidationError("--shard", "expected i/N with integers 0 <= i < N, got '" + *shard + "'");
      }
      if (request->shard_count < 1 || request->shard_index < 0 || request->shard_index >= request->shard_count)
        throw CLI::ValidationError("--shard", "expected i/N with 0 <= i < N, got '" + *shard + "'");
    }
    run_command = [request, &exit_status] { exit_status = run_experiment_process(*request); };
  });

  auto inputs = std::make_shared<std::vector<fs::path>>();
  auto out = std::make_shared<fs::path>();
  CLI::App* merge = app.add_subcommand(
      "merge",
      "Merge experiment directories (shards, reruns) into one results.jsonl sorted by key: identical duplicate "
      "rows dropped, conflicting ones an error (docs/experiments.md)");
  merge->add_option("dirs", *inputs, "Directories holding results.jsonl")->required();
  merge->add_option("--out", *out, "Output directory")->required();
  merge->callback([inputs, out, &run_command] {
    run_command = [inputs, out] { merge_results(*inputs, *out, std::cerr); };
  });
}

}  // namespace graspcell
