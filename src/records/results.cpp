// results.jsonl rows: their JSON form, written and read in one place.
#include "records/results.hpp"

#include <cmath>

#include "core/stats.hpp"
#include "records/fields.hpp"

namespace graspcell {
using nlohmann::json;
using records::Fields;
using records::or_null;

namespace {

/// A finite value, or nullopt (written as null) for an infinite or NaN one.
std::optional<double> finite(double v) { return std::isfinite(v) ? std::optional<double>(v) : std::nullopt; }

std::optional<std::vector<std::string>> optional_strings(const Fields& f, const json& object, const std::string& key) {
  if (f.find(object, key) == nullptr) return std::nullopt;
  return f.strings(object, key, key);
}

json to_json(const Instability& u) {
  return {{"phase", u.phase}, {"bodies", u.bodies}, {"condition", u.condition}};
}

Instability instability_from_json(const Fields& f, const json& u, const std::string& p) {
  return Instability{f.string(u, "phase", p + "phase"), f.strings(u, "bodies", p + "bodies"),
                     f.string(u, "condition", p + "condition")};
}

}  // namespace

std::string row_type(const json& row, const RecordSource& source) {
  return Fields(source).string(row, "type", "type");
}

LiftRecord lift_record(const LiftOutcome& o, bool timing) {
  LiftRecord r;
  r.success = o.success;
  r.failure = o.failure;
  r.object = o.object;
  r.lift_height = o.lift_height;
  r.slip_mm = o.slip_mm;
  r.tilt_deg = o.tilt_deg;
  r.min_contacts = o.min_contacts;
  r.disturbance_mm = o.disturbance_mm;
  r.score = o.score;
  r.sim_s = o.sim_s;
  if (timing) r.wall_ms = o.wall_ms;
  r.instability = o.instability;
  r.refinements = o.refinements;
  r.refined_from = o.refined_from;
  return r;
}

json to_json(const LiftRecord& r) {
  json j = {{"success", r.success},
            {"failure", records::name_or_null(r.failure)},
            {"object", r.object},
            {"lift_height", r.lift_height},
            {"slip_mm", r.slip_mm},
            {"tilt_deg", r.tilt_deg},
            {"min_contacts", r.min_contacts},
            {"disturbance_mm", r.disturbance_mm},
            {"score", r.score},
            {"sim_s", r.sim_s}};
  if (r.wall_ms) j["wall_ms"] = *r.wall_ms;
  if (r.instability) j["instability"] = to_json(*r.instability);
  j["refinements"] = r.refinements;
  if (r.refined_from) j["refined_from"] = to_json(*r.refined_from);
  return j;
}

LiftRecord lift_record_from_json(const json& j, const RecordSource& source, const std::string& key) {
  const Fields f(source);
  if (!j.is_object()) f.fail(key, "expected null or an object, got " + j.dump());
  const std::string p = key.empty() ? "" : key + ".";
  LiftRecord l;
  l.success = f.boolean(j, "success", p + "success", std::nullopt);
  l.failure = f.lift_failure(j, "failure", p + "failure");
  l.score = f.number(j, "score", p + "score", std::nullopt);
  if (!(l.score >= 0.0 && l.score <= 1.0)) f.fail(p + "score", "lift score " + std::to_string(l.score) + " is not in [0, 1]");
  l.object = static_cast<int>(f.integer(j, "object", p + "object", -1));
  l.lift_height = f.number(j, "lift_height", p + "lift_height", 0.0, NAN);
  l.slip_mm = f.number(j, "slip_mm", p + "slip_mm", 0.0, NAN);
  l.tilt_deg = f.number(j, "tilt_deg", p + "tilt_deg", 0.0, NAN);
  l.disturbance_mm = f.number(j, "disturbance_mm", p + "disturbance_mm", 0.0, NAN);
  l.min_contacts = static_cast<int>(f.number(j, "min_contacts", p + "min_contacts", 0.0));
  l.sim_s = f.number(j, "sim_s", p + "sim_s", 0.0, NAN);
  l.wall_ms = f.optional_number(j, "wall_ms", p + "wall_ms");
  if (const json* u = f.find(j, "instability"); u != nullptr && !u->is_null()) {
    l.instability = instability_from_json(f, *u, p + "instability.");
  }
  const long long refinements = f.integer(j, "refinements", p + "refinements", 0);
  if (refinements < 0 || refinements > 16) {
    f.fail(p + "refinements", std::to_string(refinements) + " refinements is not in [0, 16]");
  }
  l.refinements = static_cast<int>(refinements);
  if (const json* u = f.find(j, "refined_from"); u != nullptr && !u->is_null()) {
    if (l.refinements == 0) f.fail(p + "refined_from", "a refined_from instability with 0 refinements");
    l.refined_from = instability_from_json(f, *u, p + "refined_from.");
  }
  return l;
}

VerdictRecord verdict_record(const LiftVerdict& v, bool timing) {
  VerdictRecord r;
  r.p_success = v.p_success;
  r.lo = v.lo;
  r.hi = v.hi;
  r.trials = v.trials;
  r.successes = v.successes;
  for (const auto& [failure, count] : v.failures) r.failures[name(failure)] = count;
  r.unstable = v.unstable;
  r.refined = v.refined;
  r.sim_s = v.sim_s;
  if (timing) r.wall_ms = v.wall_ms;
  return r;
}

json to_json(const VerdictRecord& r) {
  json j = {{"p_success", r.p_success}, {"lo", r.lo},         {"hi", r.hi},
            {"trials", r.trials},       {"successes", r.successes}, {"failures", r.failures},
            {"sim_s", r.sim_s},         {"refined", r.refined}};
  if (!r.unstable.empty()) {
    json unstable = json::array();
    for (const UnstableTrial& u : r.unstable) {
      json e = to_json(u.instability);
      e["trial"] = u.trial;
      unstable.push_back(std::move(e));
    }
    j["unstable"] = std::move(unstable);
  }
  if (r.wall_ms) j["wall_ms"] = *r.wall_ms;
  return j;
}

VerdictRecord verdict_record_from_json(const json& j, const RecordSource& source, const std::string& key) {
  const Fields f(source);
  if (!j.is_object()) f.fail(key, "expected null or an object, got " + j.dump());
  const std::string p = key.empty() ? "" : key + ".";
  VerdictRecord v;
  v.p_success = f.number(j, "p_success", p + "p_success", std::nullopt, NAN);
  if (!(v.p_success >= 0.0 && v.p_success <= 1.0)) {
    f.fail(p + "p_success", "p_success " + std::to_string(v.p_success) + " is not in [0, 1]");
  }
  const long long trials = f.integer(j, "trials", p + "trials", std::nullopt);
  if (trials < 1 || trials > 1000000) f.fail(p + "trials", "a verdict needs 1 to 1e6 trials, got " + std::to_string(trials));
  v.trials = static_cast<int>(trials);
  const long long successes = f.integer(j, "successes", p + "successes", std::nullopt);
  if (successes < 0 || successes > v.trials) {
    f.fail(p + "successes", std::to_string(successes) + " successes in " + std::to_string(v.trials) + " trials");
  }
  v.successes = static_cast<int>(successes);
  // p_success is successes / trials as written (shortest round-trip text).
  if (std::abs(v.p_success - static_cast<double>(v.successes) / v.trials) > 1e-9) {
    f.fail(p + "p_success", "p_success " + std::to_string(v.p_success) + " is not successes / trials = " +
                                std::to_string(v.successes) + " / " + std::to_string(v.trials));
  }
  const auto [lo, hi] = wilson_interval(v.successes, v.trials);
  v.lo = f.number(j, "lo", p + "lo", lo, NAN);
  v.hi = f.number(j, "hi", p + "hi", hi, NAN);
  constexpr double rounding = 1e-9;  // a Wilson bound at p_success 0 or 1 may miss it by an ulp
  if (!(v.lo >= 0.0 && v.lo <= v.p_success + rounding)) {
    f.fail(p + "lo", "lo " + std::to_string(v.lo) + " is not in [0, p_success " + std::to_string(v.p_success) + "]");
  }
  if (!(v.hi >= v.p_success - rounding && v.hi <= 1.0)) {
    f.fail(p + "hi", "hi " + std::to_string(v.hi) + " is not in [p_success " + std::to_string(v.p_success) + ", 1]");
  }
  if (const json* failures = f.find(j, "failures"); failures != nullptr && !failures->is_null()) {
    if (!failures->is_object()) f.fail(p + "failures", "expected an object of counts, got " + failures->dump());
    long long failed = 0;
    for (const auto& [reason, count] : failures->items()) {
      const std::string path = p + "failures." + reason;
      if (!lift_failure_from_name(reason)) f.fail(path, "unknown failure reason \"" + reason + "\"");
      const long long n = f.integer(*failures, reason, path, std::nullopt);
      if (n < 0 || n > v.trials) f.fail(path, std::to_string(n) + " failed trials of " + std::to_string(v.trials));
      v.failures[reason] = static_cast<int>(n);
      failed += n;
    }
    if (failed > v.trials - v.successes) {
      f.fail(p + "failures", std::to_string(failed) + " failures in " + std::to_string(v.trials - v.successes) +
                                 " failed trials");
    }
  }
  if (const json* unstable = f.find(j, "unstable"); unstable != nullptr && !unstable->is_null()) {
    if (!unstable->is_array()) f.fail(p + "unstable", "expected a list of unstable trials, got " + unstable->dump());
    for (std::size_t i = 0; i < unstable->size(); ++i) {
      const std::string entry = p + "unstable[" + std::to_string(i) + "]";
      const std::string path = entry + ".";
      const json& e = (*unstable)[i];
      if (!e.is_object()) f.fail(entry, "expected an object, got " + e.dump());
      const long long trial = f.integer(e, "trial", path + "trial", std::nullopt);
      if (trial < 0 || trial >= v.trials) {
        f.fail(path + "trial", "trial " + std::to_string(trial) + " is not in [0, " + std::to_string(v.trials) + ")");
      }
      v.unstable.push_back({static_cast<int>(trial), instability_from_json(f, e, path)});
    }
    // Rows written before the list existed have the count alone.
    const auto counted = v.failures.find(name(LiftFailure::UnstableSimulation));
    const int unstable_failures = counted == v.failures.end() ? 0 : counted->second;
    if (static_cast<int>(v.unstable.size()) != unstable_failures) {
      f.fail(p + "unstable", std::to_string(v.unstable.size()) + " unstable trials named, but failures counts " +
                                 std::to_string(unstable_failures));
    }
  }
  const long long refined = f.integer(j, "refined", p + "refined", 0);
  if (refined < 0 || refined > v.trials) {
    f.fail(p + "refined", std::to_string(refined) + " refined trials of " + std::to_string(v.trials));
  }
  v.refined = static_cast<int>(refined);
  v.sim_s = f.number(j, "sim_s", p + "sim_s", 0.0, NAN);
  v.wall_ms = f.optional_number(j, "wall_ms", p + "wall_ms");
  return v;
}

CriteriaRecord criteria_record(const CriteriaValues& v, bool bound) {
  // A candidate pruning did not fully evaluate has only its pose-only
  // values (and a collision that eliminated it); the rest are null.
  const auto computed = [bound](double value) { return bound ? std::nullopt : finite(value); };
  CriteriaRecord c;
  if (!bound || v.collision) c.collision = v.collision;
  c.clearance = computed(v.clearance);
  c.centroid_distance = finite(v.centroid_distance);
  c.height = finite(v.height);
  c.angle_stddev = computed(v.angle_stddev);
  c.clearance_deviation = computed(v.clearance_deviation);
  if (!bound) c.surface_contact = v.surface_contact;
  c.friction_alignment = computed(v.friction_alignment);
  c.gravity_torque = finite(v.gravity_torque);
  c.wrench_quality = computed(v.wrench_quality);
  c.contact_area = computed(v.contact_area);
  c.grasp_depth = computed(v.grasp_depth);
  return c;
}

CriteriaRecord criteria_record_from_json(const json& j) {
  const auto value = [&j](const char* name) -> const json& {
    static const json null;
    return j.is_object() && j.contains(name) ? j[name] : null;
  };
  const auto number = [&](const char* name) {
    const json& v = value(name);
    return v.is_number() ? std::optional<double>(v.get<double>()) : std::nullopt;
  };
  CriteriaRecord c;
  if (value("collision").is_boolean()) c.collision = value("collision").get<bool>();
  c.clearance = number("clearance");
  c.centroid_distance = number("centroid_distance");
  c.height = number("height");
  c.angle_stddev = number("angle_stddev");
  c.clearance_deviation = number("clearance_deviation");
  if (value("surface_contact").is_number_integer()) c.surface_contact = value("surface_contact").get<int>();
  c.friction_alignment = number("friction_alignment");
  c.gravity_torque = number("gravity_torque");
  c.wrench_quality = number("wrench_quality");
  c.contact_area = number("contact_area");
  c.grasp_depth = number("grasp_depth");
  return c;
}

json to_json(const CriteriaRecord& c) {
  return {{"collision", or_null(c.collision)},
          {"clearance", or_null(c.clearance)},
          {"centroid_distance", or_null(c.centroid_distance)},
          {"height", or_null(c.height)},
          {"angle_stddev", or_null(c.angle_stddev)},
          {"clearance_deviation", or_null(c.clearance_deviation)},
          {"surface_contact", or_null(c.surface_contact)},
          {"friction_alignment", or_null(c.friction_alignment)},
          {"gravity_torque", or_null(c.gravity_torque)},
          {"wrench_quality", or_null(c.wrench_quality)},
          {"contact_area", or_null(c.contact_area)},
          {"grasp_depth", or_null(c.grasp_depth)}};
}

json to_json(const CriteriaScores& s) {
  return {{"clearance", s.clearance},
          {"centroid_distance", s.centroid_distance},
          {"height", s.height},
          {"angle_stddev", s.angle_stddev},
          {"clearance_deviation", s.clearance_deviation},
          {"surface_contact", s.surface_contact},
          {"friction_alignment", s.friction_alignment},
          {"gravity_torque", s.gravity_torque},
          {"wrench_quality", s.wrench_quality},
          {"contact_area", s.contact_area},
          {"grasp_depth", s.grasp_depth}};
}

json to_json(const TrialRecord& t) {
  return {{"key", t.key},
          {"type", "trial"},
          {"scene", t.scene},
          {"seed", t.seed},
          {"scene_file", t.scene_file},
          {"pile", t.pile},
          {"objects", t.objects},
          {"object", t.object},
          {"gt_object", or_null(t.gt_object)},
          {"object_kind", or_null(t.object_kind)},
          {"bagged", t.bagged},
          {"gripper", t.gripper},
          {"candidate", t.candidate},
          {"candidate_kind", t.candidate_kind},
          {"selection", t.selection},
          {"eliminated", records::name_or_null(t.eliminated)},
          {"criteria_raw", to_json(t.criteria_raw)},
          {"criteria", to_json(t.criteria)},
          {"score", t.score},
          {"rank", or_null(t.rank)},
          {"opening", t.opening},
          {"lift", t.lift ? to_json(*t.lift) : json(nullptr)},
          {"verdict", t.verdict ? to_json(*t.verdict) : json(nullptr)}};
}

CriteriaScores scores_from_json(const json& j, const RecordSource& source, const std::string& key) {
  const Fields f(source);
  if (!j.is_object()) f.fail(key, "expected an object of normalised scores, got " + j.dump());
  const auto score = [&](const char* name, std::optional<double> absent = std::nullopt) {
    const std::string path = key + "." + name;
    const double v = f.number(j, name, path, absent);
    if (!(v >= 0.0 && v <= 1.0)) f.fail(path, "normalised score " + std::to_string(v) + " is not in [0, 1]");
    return v;
  };
  CriteriaScores s;
  s.clearance = score("clearance");
  s.centroid_distance = score("centroid_distance");
  s.height = score("height");
  s.angle_stddev = score("angle_stddev");
  s.clearance_deviation = score("clearance_deviation");
  s.surface_contact = score("surface_contact");
  s.friction_alignment = score("friction_alignment");
  s.gravity_torque = score("gravity_torque");
  s.wrench_quality = score("wrench_quality", 0.0);
  s.contact_area = score("contact_area", 0.0);
  s.grasp_depth = score("grasp_depth", 0.0);
  return s;
}

TrialRecord trial_record_from_json(const json& r, const RecordSource& source) {
  const Fields f(source);
  TrialRecord t;
  t.key = f.string(r, "key", "key");
  t.scene = f.id(r, "scene", "scene");
  t.gripper = f.string(r, "gripper", "gripper");
  const json& cand = f.get(r, "candidate", "candidate");
  if (!cand.is_number_integer()) f.fail("candidate", "expected an integer id, got " + cand.dump());
  t.candidate = cand.get<int>();
  // Shown only: a kind or selection of another type is ignored.
  if (const json* k = f.find(r, "candidate_kind"); k != nullptr && k->is_string()) t.candidate_kind = k->get<std::string>();
  if (const json* s = f.find(r, "selection"); s != nullptr && s->is_string()) t.selection = s->get<std::string>();
  if (const auto object = f.optional_integer(r, "object", "object")) t.object = static_cast<int>(*object);
  f.get(r, "object_kind", "object_kind");  // required, null when no scene object matched the grasp
  t.object_kind = f.optional_string(r, "object_kind", "object_kind");
  t.gt_object = f.optional_string(r, "gt_object", "gt_object");
  t.pile = f.boolean(r, "pile", "pile", false);
  t.bagged = f.boolean(r, "bagged", "bagged", false);
  const json& elim = f.get(r, "eliminated", "eliminated");
  if (!elim.is_null() && !elim.is_string()) f.fail("eliminated", "expected null or a reason, got " + elim.dump());
  t.eliminated = f.elimination(r, "eliminated", "eliminated");
  t.criteria = scores_from_json(f.get(r, "criteria", "criteria"), source, "criteria");
  if (const json* raw = f.find(r, "criteria_raw")) t.criteria_raw = criteria_record_from_json(*raw);
  t.score = f.number(r, "score", "score", std::nullopt);
  if (const json* rank = f.find(r, "rank"); rank != nullptr && !rank->is_null()) {
    if (!rank->is_number_integer()) f.fail("rank", "expected null or an integer, got " + rank->dump());
    t.rank = rank->get<int>();
  }
  t.seed = static_cast<std::uint64_t>(f.integer(r, "seed", "seed", 0));
  if (f.find(r, "scene_file") != nullptr) t.scene_file = f.string(r, "scene_file", "scene_file");
  t.objects = static_cast<std::size_t>(f.integer(r, "objects", "objects", 0));
  t.opening = f.number(r, "opening", "opening", 0.0);
  if (const json* lift = f.find(r, "lift"); lift != nullptr && !lift->is_null())
    t.lift = lift_record_from_json(*lift, source, "lift");
  if (const json* verdict = f.find(r, "verdict"); verdict != nullptr && !verdict->is_null())
    t.verdict = verdict_record_from_json(*verdict, source, "verdict");
  return t;
}

json to_json(const SceneRecord& s) {
  json j = {{"key", s.key},     {"type", "scene"},    {"scene", s.scene},
            {"index", s.index}, {"generated", s.generated}, {"scene_file", s.scene_file},
            {"pile", s.pile},   {"seed", s.seed},     {"error", or_null(s.error)}};
  if (s.generation_index) j["generation_index"] = *s.generation_index;
  if (s.mesh_dir) j["mesh_dir"] = *s.mesh_dir;
  if (s.draws) j["draws"] = *s.draws;
  if (s.objects) j["objects"] = *s.objects;
  if (s.object_kinds) j["object_kinds"] = *s.object_kinds;
  if (s.bagged_objects) j["bagged_objects"] = *s.bagged_objects;
  if (s.grippers) j["grippers"] = *s.grippers;
  if (s.at_rest) j["at_rest"] = *s.at_rest;
  if (s.model_objects) j["model_objects"] = *s.model_objects;
  if (s.sensing) j["sensing"] = *s.sensing;
  if (s.plan) {
    j["candidates"] = s.plan->candidates;
    j["accepted"] = s.plan->accepted;
    j["best"] = or_null(s.plan->best);
  }
  if (s.execution) {
    j["executed"] = s.execution->executed;
    j["lifted"] = s.execution->lifted;
    j["best_lifted"] = or_null(s.execution->best_lifted);
  }
  if (s.timing_ms) j["timing_ms"] = *s.timing_ms;
  if (s.overlay) j["overlay"] = *s.overlay;
  return j;
}

SceneRecord scene_record_from_json(const json& r, const RecordSource& source) {
  const Fields f(source);
  SceneRecord s;
  s.scene = f.id(r, "scene", "scene");
  if (f.find(r, "key") != nullptr) s.key = f.string(r, "key", "key");
  s.index = static_cast<int>(f.integer(r, "index", "index", 0));
  s.generated = f.boolean(r, "generated", "generated", false);
  if (f.find(r, "scene_file") != nullptr) s.scene_file = f.string(r, "scene_file", "scene_file");
  s.pile = f.boolean(r, "pile", "pile", false);
  s.seed = static_cast<std::uint64_t>(f.integer(r, "seed", "seed", 0));
  s.error = f.optional_string(r, "error", "error");
  if (const auto g = f.optional_integer(r, "generation_index", "generation_index"))
    s.generation_index = static_cast<std::uint64_t>(*g);
  s.mesh_dir = f.optional_string(r, "mesh_dir", "mesh_dir");
  if (const auto n = f.optional_integer(r, "draws", "draws")) s.draws = static_cast<int>(*n);
  if (const auto n = f.optional_integer(r, "objects", "objects")) s.objects = static_cast<std::size_t>(*n);
  s.object_kinds = optional_strings(f, r, "object_kinds");
  if (const auto n = f.optional_integer(r, "bagged_objects", "bagged_objects")) s.bagged_objects = static_cast<int>(*n);
  s.grippers = optional_strings(f, r, "grippers");
  if (f.find(r, "at_rest") != nullptr) s.at_rest = f.boolean(r, "at_rest", "at_rest", std::nullopt);
  if (const auto n = f.optional_integer(r, "model_objects", "model_objects")) s.model_objects = static_cast<std::size_t>(*n);
  if (const json* sensing = f.find(r, "sensing")) s.sensing = *sensing;
  if (f.find(r, "candidates") != nullptr) {
    ScenePlanRecord p;
    p.candidates = static_cast<std::size_t>(f.integer(r, "candidates", "candidates", std::nullopt));
    p.accepted = static_cast<std::size_t>(f.integer(r, "accepted", "accepted", std::nullopt));
    if (const auto best = f.optional_integer(r, "best", "best")) p.best = static_cast<int>(*best);
    s.plan = p;
  }
  if (f.find(r, "executed") != nullptr) {
    SceneExecutionRecord e;
    e.executed = static_cast<int>(f.integer(r, "executed", "executed", std::nullopt));
    e.lifted = static_cast<int>(f.integer(r, "lifted", "lifted", std::nullopt));
    if (const json* b = f.find(r, "best_lifted"); b != nullptr && !b->is_null())
      e.best_lifted = f.boolean(r, "best_lifted", "best_lifted", std::nullopt);
    s.execution = e;
  }
  if (const json* timing = f.find(r, "timing_ms")) s.timing_ms = f.numbers(*timing, "timing_ms");
  if (const json* o = f.find(r, "overlay"); o != nullptr && o->is_string()) s.overlay = o->get<std::string>();
  return s;
}

}  // namespace graspcell
