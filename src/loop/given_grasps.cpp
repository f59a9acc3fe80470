#include "loop/given_grasps.hpp"

#include <algorithm>
#include <string>

#include "core/errors.hpp"
#include "io/grasp_file.hpp"
#include "records/json.hpp"

namespace graspcell {

std::vector<TrialRequest> read_given_grasps(const std::filesystem::path& file, const std::vector<GripperSpec>& grippers,
                                            std::optional<int> top) {
  std::vector<TrialRequest> trials;
  for (const GraspEntry& e : read_grasp_file(file, grippers.front().name, top)) {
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
    trials.push_back({grasp, e.id, "given"});
  }
  return trials;
}

GraspTrialRecord trial_row(int index, const TrialResult& trial, bool timing) {
  const Grasp& grasp = trial.request.grasp;
  GraspTrialRecord row;
  row.index = index;
  row.gripper = grasp.gripper;
  row.X_WG = grasp.X_WG;
  row.width = grasp.opening;
  row.candidate = trial.request.candidate;
  row.lift = lift_record(trial.outcome, timing);
  if (trial.verdict) row.verdict = verdict_record(*trial.verdict, timing);
  return row;
}

}  // namespace graspcell
