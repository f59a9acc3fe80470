#pragma once
/// grasps.json (docs/outputs.md): the plan's every candidate, its bests and
/// its work, as one record written by plan and read back by execute.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "plan/plan.hpp"
#include "records/results.hpp"
#include "scene/gripper.hpp"

namespace graspcell {

/// One candidate of grasps.json.
struct CandidateRecord {
  int id = 0;                 ///< index in `candidates`
  std::string gripper;        ///< gripper name
  std::string kind;           ///< "top" or "side" (kind_name)
  int object = 0;             ///< ModelObject::id
  int extrusion = 0;          ///< index in the object's extrusions
  int segment = 0;            ///< polygon edge from vertex `segment` to `segment + 1`
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();  ///< gripper frame G in world, written as "pose"
  double opening = 0.0;       ///< m, before closing
  CriteriaRecord criteria;    ///< raw criteria (null: not computed, or infinite)
  CriteriaScores normalised;  ///< each in [0, 1] (upper bounds if `bound`)
  double score = 0.0;         ///< weighted score (an upper bound if `bound`)
  bool bound = false;         ///< pruning did not evaluate it fully (Candidate::bound)
  std::optional<Elimination> eliminated;  ///< null, or the planner's reason (Candidate::eliminated)
};

/// grasps.json.
struct GraspsRecord {
  std::vector<std::string> grippers;  ///< names, in the order given to plan()
  std::vector<CandidateRecord> candidates;
  std::optional<int> best;            ///< id of the best accepted candidate (null: none)
  std::map<std::string, std::optional<int>> best_per_gripper;  ///< gripper name -> its best id
  std::map<int, std::optional<int>> best_per_object;           ///< ModelObject::id -> its best id
  std::map<int, bool> best_per_object_exact;                   ///< ModelObject::id -> certainly the exhaustive plan's
  PlanTiming timing;                  ///< the plan's work; `ms` is wall time
};

/// The record of a plan over `grippers` (those given to plan()).
GraspsRecord grasps_record(const PlanResult& result, const std::vector<GripperSpec>& grippers);
nlohmann::json to_json(const GraspsRecord& grasps);
/// One candidate as grasps.json writes it.
nlohmann::json to_json(const CandidateRecord& candidate);
/// Reads a whole grasps.json (InputError naming the file and the field).
GraspsRecord grasps_record_from_json(const nlohmann::json& j, const RecordSource& source);

}  // namespace graspcell
