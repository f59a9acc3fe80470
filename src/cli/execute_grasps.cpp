#include "cli/execute_grasps.hpp"

#include <chrono>
#include <stdexcept>
#include <string>

#include "core/clock.hpp"
#include "core/errors.hpp"
#include "io/io.hpp"
#include "loop/given_grasps.hpp"
#include "records/json.hpp"

namespace graspcell {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

/// Writes settled.json as soon as the scene is settled (or reused).
class SettledWriter : public LoopObserver {
 public:
  SettledWriter(const fs::path& file, const Scene& scene) : file_(file), scene_(scene) {}
  void stage_done(Stage stage, bool, const LoopResult& result) override {
    if (stage == Stage::Settle) write_json(file_, settled_to_json(*result.settled, scene_));
  }

 private:
  fs::path file_;
  const Scene& scene_;
};

}  // namespace

void execute_grasp_file(const RunRequest& request, const LoopInputs& in, std::ostream& out, std::ostream& log) {
  const auto start = std::chrono::steady_clock::now();
  if (!request.grasps) throw std::logic_error("execute_grasp_file: no grasps file");
  if (in.grippers.empty()) throw std::logic_error("execute_grasp_file: no gripper loaded");
  const fs::path& file = *request.grasps;
  if (request.jobs < 1) throw InputError(file, 0, "--jobs", "must be >= 1");

  // Read and check everything before writing anything.
  LoopGiven given;
  given.grasps = read_given_grasps(file, in.grippers, request.top);
  const bool reused = request.from.has_value();
  if (reused) {
    const fs::path settled_file = *request.from / "settled.json";
    if (!fs::is_regular_file(settled_file)) throw InputError(settled_file, 0, "--from", "the earlier run has no such file");
    given.settled = settled_from_json(read_json(settled_file), in.scene, settled_file);
  }

  fs::create_directories(request.out);
  LoopRequest loop_request;
  loop_request.last = Stage::Execute;
  loop_request.trial_jobs = request.jobs;
  SettledWriter writer(request.out / "settled.json", in.scene);
  Loop loop;
  const LoopResult result = loop.run(in, loop_request, std::move(given), &writer);

  std::string rows;
  int lifted = 0;
  for (std::size_t i = 0; i < result.trials.size(); ++i) {
    const TrialResult& t = result.trials[i];
    rows += to_json(trial_row(static_cast<int>(i), t, request.timing)).dump() + "\n";
    lifted += t.outcome.success ? 1 : 0;
  }
  // All rows go to a temporary file that is fsynced and renamed: a killed run
  // leaves the old trials.jsonl or the complete new one, never a part.
  write_text(request.out / "trials.jsonl", rows);

  ExecuteSummaryRecord summary;
  summary.scene = in.scene.name;
  summary.scene_file = fs::absolute(request.scene).string();
  summary.grasps_file = fs::absolute(file).string();
  summary.settled_reused = reused;
  summary.trials = result.trials.size();
  summary.lifted = lifted;
  if (request.timing) {
    summary.total_ms = ms_since(start);
    summary.jobs = request.jobs;
  }
  write_json(request.out / "summary.json", to_json(summary));
  log << "execute: " << result.trials.size() << " grasps from " << file.string()
      << (reused ? " (settled scene reused)" : "") << "\n";
  out << "executed " << result.trials.size() << " grasps: " << lifted << " lifted\n";
}

}  // namespace graspcell
