#include "cli/execute_grasps.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <stdexcept>
#include <string>
#include <thread>

#include "io/grasp_file.hpp"
#include "io/io.hpp"
#include "records/json.hpp"
#include "scene/load.hpp"

namespace graspcell {
namespace fs = std::filesystem;
using nlohmann::json;

std::vector<LiftOutcome> run_trials(const Scene& scene, const SettledScene& settled,
                                    const std::vector<const GripperSpec*>& grippers, const std::vector<Grasp>& grasps,
                                    const LiftProtocol& protocol, int jobs) {
  if (jobs < 1) throw std::invalid_argument("run_trials: jobs must be >= 1, got " + std::to_string(jobs));
  if (grippers.size() != grasps.size()) throw std::invalid_argument("run_trials: one gripper per grasp expected");
  const std::size_t n = grasps.size();
  std::vector<LiftOutcome> outcomes(n);
  std::vector<std::exception_ptr> errors(n);
  std::atomic<std::size_t> next{0};
  // Each worker takes the next index and writes only its own slot.
  auto work = [&]() {
    for (std::size_t i = next++; i < n; i = next++) {
      try {
        outcomes[i] = run_lift_trial(scene, settled, *grippers[i], grasps[i], protocol);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  const std::size_t workers = std::min<std::size_t>(static_cast<std::size_t>(jobs), std::max<std::size_t>(n, 1));
  std::vector<std::thread> threads;
  for (std::size_t t = 1; t < workers; ++t) threads.emplace_back(work);
  work();
  for (std::thread& t : threads) t.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  return outcomes;
}

GraspTrialRecord trial_row(int index, const Grasp& grasp, std::optional<int> candidate, const LiftOutcome& outcome,
                           bool timing) {
  GraspTrialRecord row;
  row.index = index;
  row.gripper = grasp.gripper;
  row.X_WG = grasp.X_WG;
  row.width = grasp.opening;
  row.candidate = candidate;
  row.lift = lift_record(outcome, timing);
  return row;
}

void execute_grasp_file(const RunRequest& request, const Scene& scene, const std::vector<GripperSpec>& grippers,
                        const LiftProtocol& protocol, const SettleParams& settle_params, std::ostream& out,
                        std::ostream& log) {
  const auto start = std::chrono::steady_clock::now();
  if (!request.grasps) throw std::logic_error("execute_grasp_file: no grasps file");
  if (grippers.empty()) throw std::logic_error("execute_grasp_file: no gripper loaded");
  const fs::path& file = *request.grasps;
  if (request.jobs < 1) throw InputError(file, 0, "--jobs", "must be >= 1");

  // Read and check everything before writing anything.
  const std::vector<GraspEntry> entries = read_grasp_file(file, grippers.front().name, request.top);
  std::vector<Grasp> grasps;
  std::vector<const GripperSpec*> specs;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const GraspEntry& e = entries[i];
    const std::string key = e.line > 0 ? std::string() : "candidates[id " + std::to_string(e.id.value_or(-1)) + "].";
    const auto g = std::find_if(grippers.begin(), grippers.end(), [&](const GripperSpec& s) { return s.name == e.gripper; });
    if (g == grippers.end())
      throw InputError(file, e.line, key + "gripper", "gripper '" + e.gripper + "' is not loaded by this run");
    if (e.width < g->opening_min - 1e-9 || e.width > g->opening_max + 1e-9) {
      throw InputError(file, e.line, key + (e.line > 0 ? "width" : "opening"),
                       "opening " + std::to_string(e.width) + " m outside gripper " + g->name + "'s [" +
                           std::to_string(g->opening_min) + ", " + std::to_string(g->opening_max) + "]");
    }
    Grasp grasp;
    grasp.gripper = e.gripper;
    grasp.X_WG = e.X_WG;
    grasp.opening = e.width;
    grasps.push_back(grasp);
    specs.push_back(&*g);
  }
  SettledScene settled;
  bool reused = false;
  if (request.from) {
    const fs::path settled_file = *request.from / "settled.json";
    if (!fs::is_regular_file(settled_file)) throw InputError(settled_file, 0, "--from", "the earlier run has no such file");
    settled = settled_from_json(read_json(settled_file), scene, settled_file);
    reused = true;
  }

  fs::create_directories(request.out);
  if (!reused) settled = settle(scene, settle_params);
  write_json(request.out / "settled.json", settled_to_json(settled, scene));

  const std::vector<LiftOutcome> outcomes = run_trials(scene, settled, specs, grasps, protocol, request.jobs);
  std::string rows;
  int lifted = 0;
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    rows += to_json(trial_row(static_cast<int>(i), grasps[i], entries[i].id, outcomes[i], request.timing)).dump() + "\n";
    lifted += outcomes[i].success ? 1 : 0;
  }
  // All rows go to a temporary file that is fsynced and renamed: a killed run
  // leaves the old trials.jsonl or the complete new one, never a part.
  write_text(request.out / "trials.jsonl", rows);

  ExecuteSummaryRecord summary;
  summary.scene = scene.name;
  summary.scene_file = fs::absolute(request.scene).string();
  summary.grasps_file = fs::absolute(file).string();
  summary.settled_reused = reused;
  summary.trials = outcomes.size();
  summary.lifted = lifted;
  if (request.timing) {
    summary.total_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    summary.jobs = request.jobs;
  }
  write_json(request.out / "summary.json", to_json(summary));
  log << "execute: " << outcomes.size() << " grasps from " << file.string() << (reused ? " (settled scene reused)" : "")
      << "\n";
  out << "executed " << outcomes.size() << " grasps: " << lifted << " lifted\n";
}

}  // namespace graspcell
