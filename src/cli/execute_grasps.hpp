#pragma once
/// `graspcell execute SCENE --grasps FILE`: a batch of lift trials, one fresh
/// Bullet world per grasp, from one settled scene, written to trials.jsonl
/// (docs/outputs.md, docs/physics.md "Batch execution").
#include <ostream>
#include <optional>
#include <vector>

#include "cli/pipeline.hpp"
#include "physics/physics.hpp"
#include "records/run_files.hpp"

namespace graspcell {

/// Runs trial i = run_lift_trial(scene, settled, *grippers[i], grasps[i],
/// protocol) for every i on `jobs` std::threads (each trial its own world, so
/// no locks) and returns the outcomes in input order; the outcomes do not
/// depend on `jobs` (except wall_ms). Rethrows the exception of the
/// lowest-index trial that threw, after every worker has stopped.
/// Throws std::invalid_argument if jobs < 1 or the sizes differ.
std::vector<LiftOutcome> run_trials(const Scene& scene, const SettledScene& settled,
                                    const std::vector<const GripperSpec*>& grippers, const std::vector<Grasp>& grasps,
                                    const LiftProtocol& protocol, int jobs);

/// The trials.jsonl row of grasp `index` of the grasps file (`candidate`: its
/// id in a grasps.json); `wall_ms` only if `timing`.
GraspTrialRecord trial_row(int index, const Grasp& grasp, std::optional<int> candidate, const LiftOutcome& outcome,
                           bool timing);

/// The --grasps path of `graspcell execute`: reads request.grasps (InputError
/// before anything is written), settles the scene (or reuses
/// request.from/settled.json), runs every grasp and writes DIR/settled.json,
/// DIR/trials.jsonl and DIR/summary.json atomically.
void execute_grasp_file(const RunRequest& request, const Scene& scene, const std::vector<GripperSpec>& grippers,
                        const LiftProtocol& protocol, const SettleParams& settle_params, std::ostream& out,
                        std::ostream& log);

}  // namespace graspcell
