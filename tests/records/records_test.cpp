/// The records' JSON forms: record -> JSON text -> record gives the same
/// record, and a malformed row is an InputError naming file, line and field.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include "records/grasps.hpp"
#include "records/json.hpp"
#include "records/results.hpp"
#include "records/run_files.hpp"
#include "core/errors.hpp"
#include "core/stats.hpp"

namespace graspcell {
namespace {
using nlohmann::json;

const RecordSource kSource{"dir/results.jsonl", 7};

/// The record as a row reads it back from its written text.
template <typename Record, typename Read>
Record through_text(const Record& record, Read read) {
  return read(json::parse(to_json(record).dump()), kSource);
}

LiftRecord lifted() {
  LiftOutcome o;
  o.success = true;
  o.object = 2;
  o.lift_height = 0.05;
  o.slip_mm = 0.236;
  o.tilt_deg = 1.5;
  o.min_contacts = 3;
  o.disturbance_mm = 0.1 + 0.2;
  o.score = 1.0 / 3.0;
  o.sim_s = 3.0;
  o.wall_ms = 12.5;
  return lift_record(o, true);
}

TrialRecord trial() {
  TrialRecord t;
  t.key = "gen-000001/parallel/4";
  t.scene = "gen-000001";
  t.seed = 18446744073709551557ULL;  // above 2^63: written unsigned
  t.scene_file = "scenes/gen-000001.yaml";
  t.pile = true;
  t.objects = 3;
  t.object = 1;
  t.gt_object = "box_1";
  t.object_kind = "box";
  t.bagged = true;
  t.gripper = "parallel";
  t.candidate = 4;
  t.candidate_kind = "side";
  t.selection = "top";
  CriteriaValues v;
  v.clearance = std::numeric_limits<double>::infinity();  // no pad ray met the object: null
  v.centroid_distance = 0.01;
  v.height = 0.02;
  v.surface_contact = 2;
  v.gravity_torque = 1e-300;
  v.wrench_quality = 0.125;
  v.contact_area = 4e-4;
  v.grasp_depth = 0.03;
  t.criteria_raw = criteria_record(v, false);
  t.criteria.clearance = 0.5;
  t.criteria.wrench_quality = 0.25;
  t.criteria.height = 5e-324;
  t.criteria.gravity_torque = 1.0;
  t.score = 0.236;
  t.rank = 2;
  t.opening = 0.08;
  t.lift = lifted();
  return t;
}

void expect_same(const TrialRecord& a, const TrialRecord& b) {
  EXPECT_EQ(to_json(a), to_json(b));
  EXPECT_EQ(a.key, b.key);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.object, b.object);
  EXPECT_EQ(a.gt_object, b.gt_object);
  EXPECT_EQ(a.object_kind, b.object_kind);
  EXPECT_EQ(a.eliminated, b.eliminated);
  EXPECT_EQ(a.criteria_raw.clearance, b.criteria_raw.clearance);
  EXPECT_EQ(a.criteria_raw.surface_contact, b.criteria_raw.surface_contact);
  EXPECT_EQ(a.criteria.height, b.criteria.height);
  EXPECT_EQ(a.score, b.score);
  EXPECT_EQ(a.rank, b.rank);
  ASSERT_EQ(a.lift.has_value(), b.lift.has_value());
  if (a.lift) {
    EXPECT_EQ(a.lift->disturbance_mm, b.lift->disturbance_mm);
    EXPECT_EQ(a.lift->wall_ms, b.lift->wall_ms);
  }
}

TEST(TrialRecord, RoundTripsThroughItsText) {
  const TrialRecord t = trial();
  expect_same(through_text(t, trial_record_from_json), t);
  EXPECT_FALSE(t.criteria_raw.clearance.has_value());

  TrialRecord eliminated = t;  // not executed, no object matched, no rank, untimed
  eliminated.eliminated = Elimination::Clearance;
  eliminated.gt_object.reset();
  eliminated.object_kind.reset();
  eliminated.rank.reset();
  eliminated.lift.reset();
  expect_same(through_text(eliminated, trial_record_from_json), eliminated);
  EXPECT_TRUE(to_json(eliminated)["lift"].is_null());
}

TEST(TrialRecord, BoundCandidatesHaveOnlyPoseOnlyCriteria) {
  CriteriaValues v;
  v.collision = false;
  v.height = 0.03;
  const json j = to_json(criteria_record(v, true));
  EXPECT_TRUE(j["collision"].is_null());
  EXPECT_TRUE(j["clearance"].is_null());
  EXPECT_TRUE(j["surface_contact"].is_null());
  EXPECT_EQ(j["height"], 0.03);
  v.collision = true;  // the collision that eliminated it is kept
  EXPECT_EQ(to_json(criteria_record(v, true))["collision"], true);
}

TEST(TrialRecord, UntimedLiftHasNoWallTime) {
  LiftOutcome o;
  o.wall_ms = 3.0;
  EXPECT_FALSE(to_json(lift_record(o, false)).contains("wall_ms"));
  EXPECT_EQ(to_json(lift_record(o, true))["wall_ms"], 3.0);
}

/// The InputError of reading `row` as a trial row from kSource.
InputError trial_error(const json& row) {
  try {
    trial_record_from_json(row, kSource);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for " << row.dump();
  return InputError("", 0, "", "");
}

TEST(TrialRecord, MalformedRowsNameFileLineAndField) {
  json missing = to_json(trial());
  missing["criteria"].erase("height");
  InputError e = trial_error(missing);
  EXPECT_EQ(e.file(), kSource.file);
  EXPECT_EQ(e.line(), 7);
  EXPECT_EQ(e.key(), "criteria.height");

  json wrong = to_json(trial());
  wrong["lift"]["success"] = "yes";
  e = trial_error(wrong);
  EXPECT_EQ(e.line(), 7);
  EXPECT_EQ(e.key(), "lift.success");

  json out_of_range = to_json(trial());
  out_of_range["criteria"]["clearance"] = 1.5;
  EXPECT_EQ(trial_error(out_of_range).key(), "criteria.clearance");


  json no_key = to_json(trial());
  no_key.erase("key");
  EXPECT_EQ(trial_error(no_key).key(), "key");
}

TEST(TrialRecord, ARefinedLiftKeepsItsRefinementsAndTheFirstRunsInstability) {
  LiftOutcome o;
  o.success = true;
  o.score = 0.5;
  o.refinements = 1;
  o.refined_from = Instability{"close", {"single finger", "object 0 (tube_0)"},
                               "penetration 10.4 mm > max_penetration 10.0 mm"};
  TrialRecord t = trial();
  t.lift = lift_record(o, false);
  const TrialRecord back = through_text(t, trial_record_from_json);
  ASSERT_TRUE(back.lift && back.lift->refined_from);
  EXPECT_EQ(back.lift->refinements, 1);
  EXPECT_EQ(back.lift->refined_from->phase, "close");
  EXPECT_EQ(back.lift->refined_from->bodies, o.refined_from->bodies);
  EXPECT_EQ(back.lift->refined_from->condition, o.refined_from->condition);
  EXPECT_FALSE(back.lift->instability);
  // A lift never refined says so, and rows written before refinement read as 0.
  json plain = to_json(trial());
  EXPECT_EQ(plain["lift"]["refinements"], 0);
  EXPECT_FALSE(plain["lift"].contains("refined_from"));
  plain["lift"].erase("refinements");
  EXPECT_EQ(trial_record_from_json(plain, kSource).lift->refinements, 0);

  json negative = to_json(t);
  negative["lift"]["refinements"] = -1;
  EXPECT_EQ(trial_error(negative).key(), "lift.refinements");
  json unrefined = to_json(t);
  unrefined["lift"]["refinements"] = 0;
  EXPECT_EQ(trial_error(unrefined).key(), "lift.refined_from");
  json bad_from = to_json(t);
  bad_from["lift"]["refined_from"].erase("phase");
  EXPECT_EQ(trial_error(bad_from).key(), "lift.refined_from.phase");
}

VerdictRecord verdict() { return VerdictRecord{0.75, 0.41, 0.93, 8, 6, {{"missed", 2}}, 21.5, 130.0, {}}; }

TEST(VerdictRecord, RoundTripsInATrialRow) {
  TrialRecord t = trial();
  t.verdict = verdict();
  const TrialRecord back = through_text(t, trial_record_from_json);
  expect_same(back, t);
  ASSERT_TRUE(back.verdict);
  EXPECT_EQ(back.verdict->failures, (std::map<std::string, int>{{"missed", 2}}));
  EXPECT_TRUE(to_json(trial())["verdict"].is_null());
  EXPECT_FALSE(to_json(verdict()).contains("unstable"));
}

TEST(VerdictRecord, UnstableTrialsRoundTripWithTheirIndexPhaseBodiesAndCondition) {
  VerdictRecord v = verdict();
  v.failures = {{"missed", 1}, {"unstable simulation", 1}};
  v.unstable = {{5, Instability{"close", {"single finger", "object 1 (tube_1)"}, "penetration 10.4 mm > max_penetration 10.0 mm"}}};
  const json j = json::parse(to_json(v).dump());
  EXPECT_EQ(j["unstable"][0]["trial"], 5);
  const VerdictRecord back = verdict_record_from_json(j, kSource, "verdict");
  ASSERT_EQ(back.unstable.size(), 1u);
  EXPECT_EQ(back.unstable[0].trial, 5);
  EXPECT_EQ(back.unstable[0].instability.phase, "close");
  EXPECT_EQ(back.unstable[0].instability.bodies, v.unstable[0].instability.bodies);
  EXPECT_EQ(back.unstable[0].instability.condition, v.unstable[0].instability.condition);
  EXPECT_EQ(to_json(back), to_json(v));
  v.refined = 3;
  EXPECT_EQ(verdict_record_from_json(json::parse(to_json(v).dump()), kSource, "verdict").refined, 3);
}

TEST(VerdictRecord, IntervalDefaultsToWilsonAndOtherFieldsAreOptional) {
  const json j = {{"p_success", 0.0}, {"trials", 4}, {"successes", 0}};
  const VerdictRecord v = verdict_record_from_json(j, kSource, "verdict");
  const auto [lo, hi] = wilson_interval(0, 4);
  EXPECT_EQ(v.lo, lo);
  EXPECT_EQ(v.hi, hi);
  EXPECT_TRUE(v.failures.empty());
  EXPECT_FALSE(v.wall_ms);
  // At p_success 1 the Wilson bound is 1 up to rounding: accepted as written.
  const json all = {{"p_success", 1.0}, {"trials", 16}, {"successes", 16}, {"hi", wilson_interval(16, 16).second}};
  EXPECT_EQ(verdict_record_from_json(all, kSource, "verdict").successes, 16);
}

TEST(VerdictRecord, BadFieldsNameFileLineAndField) {
  const json good = to_json(verdict());
  const auto with = [&](const std::string& field, const json& value) {
    json row = to_json(trial());
    row["verdict"] = good;
    row["verdict"][field] = value;
    return row;
  };
  const auto without = [&](const std::string& field) {
    json row = with(field, nullptr);
    row["verdict"].erase(field);
    return row;
  };
  const std::vector<std::pair<json, std::string>> cases = {
      {with("p_success", 1.5), "verdict.p_success"},
      {with("p_success", -0.25), "verdict.p_success"},
      {with("p_success", nullptr), "verdict.p_success"},
      {with("p_success", "0.75"), "verdict.p_success"},
      {without("p_success"), "verdict.p_success"},
      {with("p_success", 0.5), "verdict.p_success"},  // not 6 / 8
      {with("trials", 0), "verdict.trials"},
      {with("trials", 8.5), "verdict.trials"},
      {with("trials", 5000000000LL), "verdict.trials"},
      {without("trials"), "verdict.trials"},
      {with("successes", 9), "verdict.successes"},
      {with("successes", -1), "verdict.successes"},
      {without("successes"), "verdict.successes"},
      {with("lo", 0.8), "verdict.lo"},  // above p_success
      {with("hi", 1.5), "verdict.hi"},
      {with("hi", 0.5), "verdict.hi"},  // below p_success
      {with("lo", "low"), "verdict.lo"},
      {with("hi", "high"), "verdict.hi"},
      {with("failures", "missed"), "verdict.failures"},
      {with("failures", json{{"slipped", 2}}), "verdict.failures.slipped"},
      {with("failures", json{{"missed", -1}}), "verdict.failures.missed"},
      {with("failures", json{{"missed", 1.5}}), "verdict.failures.missed"},
      {with("failures", json{{"missed", 2}, {"unstable simulation", 1}}), "verdict.failures"},  // 3 of 2 failed
      {with("sim_s", "long"), "verdict.sim_s"},
      {with("refined", -1), "verdict.refined"},
      {with("refined", 9), "verdict.refined"},  // of 8 trials
      {with("refined", "some"), "verdict.refined"},
      {with("wall_ms", "slow"), "verdict.wall_ms"},
      {with("unstable", "close"), "verdict.unstable"},
      {with("unstable", json::array({3})), "verdict.unstable[0]"},
      {with("unstable", json::array({{{"trial", 8}, {"phase", "close"}, {"bodies", json::array()}, {"condition", "x"}}})),
       "verdict.unstable[0].trial"},  // 8 trials: indices 0 to 7
      {with("unstable", json::array({{{"trial", 1}, {"bodies", json::array()}, {"condition", "x"}}})),
       "verdict.unstable[0].phase"},
      // A well-formed entry, but failures counts no unstable simulation.
      {with("unstable", json::array({{{"trial", 1}, {"phase", "close"}, {"bodies", json::array()}, {"condition", "x"}}})),
       "verdict.unstable"},
  };
  for (const auto& [row, key] : cases) {
    const InputError e = trial_error(row);
    EXPECT_EQ(e.file(), kSource.file) << row["verdict"].dump();
    EXPECT_EQ(e.line(), 7) << row["verdict"].dump();
    EXPECT_EQ(e.key(), key) << row["verdict"].dump() << ": " << e.what();
  }
  json fewer_named = with("failures", json{{"missed", 1}, {"unstable simulation", 1}});
  fewer_named["verdict"]["unstable"] = json::array();
  EXPECT_EQ(trial_error(fewer_named).key(), "verdict.unstable");
  json not_object = to_json(trial());
  not_object["verdict"] = 3;
  EXPECT_EQ(trial_error(not_object).key(), "verdict");
}

SceneRecord scene() {
  SceneRecord s;
  s.key = "gen-000001/scene";
  s.scene = "gen-000001";
  s.index = 1;
  s.generated = true;
  s.scene_file = "scenes/gen-000001.yaml";
  s.seed = 42;
  s.generation_index = 1;
  s.mesh_dir = "meshes/ycb";
  s.objects = 3;
  s.object_kinds = std::vector<std::string>{"box", "mesh", "cylinder"};
  s.bagged_objects = 1;
  s.grippers = std::vector<std::string>{"parallel"};
  s.at_rest = true;
  s.model_objects = 2;
  s.sensing = json{{"mean_iou", 0.9}, {"objects", {{"median_abs_mm", nullptr}}}};
  s.plan = ScenePlanRecord{120, 40, 7};
  s.execution = SceneExecutionRecord{5, 3, false};
  s.timing_ms = std::map<std::string, double>{{"load", 1.5}, {"total", 9.25}};
  return s;
}

TEST(SceneRecord, RoundTripsThroughItsText) {
  const SceneRecord s = scene();
  const SceneRecord back = through_text(s, scene_record_from_json);
  EXPECT_EQ(to_json(back), to_json(s));
  EXPECT_EQ(back.plan->best, 7);
  EXPECT_EQ(back.execution->best_lifted, false);
  EXPECT_EQ(back.timing_ms, s.timing_ms);

  SceneRecord failed;  // failed while loading: only the fields every scene row has
  failed.key = "a/scene";
  failed.scene = "a";
  failed.scene_file = "scenes/a.yaml";
  failed.error = "scenes/a.yaml:3: objects: missing field";
  const json j = to_json(failed);
  EXPECT_FALSE(j.contains("candidates"));
  EXPECT_FALSE(j.contains("best"));
  EXPECT_FALSE(j.contains("timing_ms"));
  EXPECT_EQ(to_json(through_text(failed, scene_record_from_json)), j);
}

TEST(SceneRecord, MalformedRowsNameFileLineAndField) {
  json bad = to_json(scene());
  bad["executed"] = "five";
  try {
    scene_record_from_json(bad, kSource);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), kSource.file);
    EXPECT_EQ(e.line(), 7);
    EXPECT_EQ(e.key(), "executed");
  }
}

TEST(RunTrialRecord, RoundTripsThroughItsText) {
  RunTrialRecord t{lifted(), 12, std::nullopt};
  EXPECT_EQ(to_json(through_text(t, run_trial_record_from_json)), to_json(t));
  t.verdict = VerdictRecord{0.75, 0.41, 0.93, 8, 6, {{"missed", 2}}, 21.5, 130.0, {}};
  EXPECT_EQ(to_json(through_text(t, run_trial_record_from_json)), to_json(t));
  RunTrialRecord none;
  none.lift.failure = LiftFailure::NoGrasp;
  const RunTrialRecord back = through_text(none, run_trial_record_from_json);
  EXPECT_EQ(to_json(back), to_json(none));
  EXPECT_FALSE(back.grasp.has_value());
}

TEST(GraspTrialRecord, RoundTripsThroughItsText) {
  GraspTrialRecord r;
  r.index = 3;
  r.gripper = "parallel";
  r.X_WG.translation() = Eigen::Vector3d(0.1, -0.2, 0.3);
  r.width = 0.07;
  r.candidate = 9;
  r.lift = lifted();
  const GraspTrialRecord back = through_text(r, grasp_trial_record_from_json);
  EXPECT_EQ(to_json(back), to_json(r));
  EXPECT_TRUE(back.X_WG.isApprox(r.X_WG));

  json bad = to_json(r);
  bad["pose"]["orientation"] = {0, 0, 0, 0};
  try {
    grasp_trial_record_from_json(bad, kSource);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 7);
    EXPECT_EQ(e.key(), "pose.orientation");
  }
}

TEST(RunSummaryRecord, RoundTripsThroughItsText) {
  RunSummaryRecord s;
  s.scene = "demo";
  s.scene_file = "/work/scenes/demo.yaml";
  s.seed = 7;
  s.model = ModelSummaryRecord{std::nullopt, 2, 5, {3, 4}};
  s.plan = PlanSummaryRecord{100, 30};
  s.planned = true;
  s.best = 4;
  s.execution = ExecutionSummaryRecord{false, LiftFailure::Missed};
  s.timing_ms = {{"plan", 0.236}};
  EXPECT_EQ(to_json(through_text(s, run_summary_record_from_json)), to_json(s));

  RunSummaryRecord render;  // `graspcell render`: no model, no plan, no best
  render.scene = "demo";
  render.scene_file = "/work/scenes/demo.yaml";
  const json j = to_json(render);
  EXPECT_FALSE(j.contains("best"));
  EXPECT_EQ(j["timing_ms"], json::object());
  EXPECT_EQ(to_json(through_text(render, run_summary_record_from_json)), j);
}

TEST(ExecuteSummaryRecord, RoundTripsThroughItsText) {
  ExecuteSummaryRecord s{"demo", "/s/demo.yaml", "/g/grasps.json", true, 5, 2, 812.5, 2};
  EXPECT_EQ(to_json(through_text(s, execute_summary_record_from_json)), to_json(s));
  s.total_ms.reset();
  s.jobs.reset();
  const json j = to_json(s);
  EXPECT_FALSE(j.contains("timing_ms"));
  EXPECT_EQ(j["settled"], "reused");
  EXPECT_EQ(to_json(through_text(s, execute_summary_record_from_json)), j);
}

TEST(GraspsRecord, RoundTripsThroughItsText) {
  GraspsRecord g;
  g.grippers = {"parallel", "wide"};
  CandidateRecord c;
  c.id = 0;
  c.gripper = "wide";
  c.kind = "top";
  c.object = 1;
  c.X_WG.translation() = Eigen::Vector3d(0.1, 0.0, 0.05);
  c.opening = 0.08;
  CriteriaValues v;
  v.height = 0.05;
  c.criteria = criteria_record(v, true);
  c.normalised.height = 0.25;
  c.score = 0.236;
  c.bound = true;
  c.eliminated = Elimination::Pruned;
  g.candidates = {c};
  g.best_per_gripper = {{"parallel", std::nullopt}, {"wide", 0}};
  g.best_per_object = {{1, 0}, {10, std::nullopt}};  // keys as text: "1" < "10"
  g.best_per_object_exact = {{1, true}, {10, false}};
  g.timing = PlanTiming{1, 2, 1, 0.5};
  const GraspsRecord back = through_text(g, grasps_record_from_json);
  EXPECT_EQ(to_json(back), to_json(g));
  EXPECT_EQ(back.best_per_object, g.best_per_object);
  EXPECT_EQ(back.candidates.at(0).eliminated, Elimination::Pruned);
  EXPECT_TRUE(back.candidates.at(0).X_WG.isApprox(c.X_WG));

  json bad = to_json(g);
  bad["candidates"][0]["opening"] = "wide";
  try {
    grasps_record_from_json(bad, {"out/grasps.json", 0});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "out/grasps.json");
    EXPECT_EQ(e.key(), "candidates[0].opening");
  }
}

// The records' numbers go through nlohmann::json's dump, which writes a text
// that reads back as exactly the same double (Grisu2: the shortest in almost
// every case, one or two digits longer in rare ones).
TEST(RecordNumbers, JsonTextReadsBackExactly) {
  for (const double v : {0.236, 0.1 + 0.2, 1e-300, 5e-324, 1.0 / 3.0, 0.05, 12.5}) {
    const std::string text = json(v).dump();
    EXPECT_EQ(std::strtod(text.c_str(), nullptr), v) << text;
  }
  EXPECT_EQ(json(0.236).dump(), "0.236");
  EXPECT_EQ(json(0.1 + 0.2).dump(), "0.30000000000000004");
}

}  // namespace
}  // namespace graspcell
