// Success models: hand-made data whose answer is known, the file round trip
// and its errors, and ranking a plan by a model.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "core/errors.hpp"
#include "rank/success_model.hpp"

namespace graspcell {
namespace {

namespace fs = std::filesystem;

/// Rows with uniform random features; success exactly when clearance > 0.5.
void threshold_rows(std::vector<SuccessFeatures>& features, std::vector<double>& targets, int n) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < n; ++i) {
    SuccessFeatures f{};
    for (double& x : f) x = u(rng);
    f[11] = i % 2;
    features.push_back(f);
    targets.push_back(f[0] > 0.5 ? 1.0 : 0.0);
  }
}

SuccessFeatures with_clearance(double c) {
  SuccessFeatures f{};
  f.fill(0.5);
  f[0] = c;
  f[11] = 0;
  return f;
}

fs::path temp_file(const std::string& name) {
  return fs::temp_directory_path() / ("graspcell_rank_" + std::to_string(::getpid()) + "_" + name);
}

TEST(SuccessFeatures, FollowTheCriteriaAndTheKind) {
  CriteriaScores s;
  s.clearance = 0.1;
  s.height = 0.3;
  s.grasp_depth = 0.9;
  const SuccessFeatures top = success_features(s, GraspKind::Top), side = success_features(s, GraspKind::Side);
  EXPECT_EQ(top[0], 0.1);
  EXPECT_EQ(top[2], 0.3);
  EXPECT_EQ(top[10], 0.9);
  EXPECT_EQ(top[11], 0.0);
  EXPECT_EQ(side[11], 1.0);
  EXPECT_STREQ(kSuccessFeatureNames[10], "grasp_depth");
}

TEST(SuccessModel, LogisticLearnsAThreshold) {
  std::vector<SuccessFeatures> f;
  std::vector<double> t;
  threshold_rows(f, t, 400);
  const SuccessModel m = SuccessModel::fit(SuccessModelKind::Logistic, f, t, {});
  EXPECT_EQ(m.kind(), SuccessModelKind::Logistic);
  EXPECT_GT(m.predict(with_clearance(0.95)), 0.8);
  EXPECT_LT(m.predict(with_clearance(0.05)), 0.2);
  double previous = -1.0;
  for (double c = 0.0; c <= 1.0; c += 0.1) {
    const double p = m.predict(with_clearance(c));
    EXPECT_GE(p, previous) << "not increasing in clearance at " << c;
    previous = p;
  }
}

TEST(SuccessModel, ForestRegressesASuccessRate) {
  std::vector<SuccessFeatures> f;
  std::vector<double> t;
  threshold_rows(f, t, 600);
  for (std::size_t i = 0; i < f.size(); ++i) t[i] = f[i][2];  // success rate = the height score
  const SuccessModel m = SuccessModel::fit(SuccessModelKind::Forest, f, t, {});
  SuccessFeatures low = with_clearance(0.5), high = with_clearance(0.5);
  low[2] = 0.1;
  high[2] = 0.9;
  EXPECT_NEAR(m.predict(low), 0.1, 0.15);
  EXPECT_NEAR(m.predict(high), 0.9, 0.15);
}

TEST(SuccessModel, FitsAreDeterministic) {
  std::vector<SuccessFeatures> f;
  std::vector<double> t;
  threshold_rows(f, t, 300);
  for (SuccessModelKind kind : {SuccessModelKind::Logistic, SuccessModelKind::Forest}) {
    const SuccessModel a = SuccessModel::fit(kind, f, t, {}), b = SuccessModel::fit(kind, f, t, {});
    for (int i = 0; i < 50; ++i) EXPECT_EQ(a.predict(f[static_cast<std::size_t>(i)]), b.predict(f[static_cast<std::size_t>(i)]));
  }
}

TEST(SuccessModel, LogisticMatchesASoftTargetsMean) {
  // Constant features, soft targets averaging 0.3: the maximum-likelihood
  // intercept gives exactly the mean (no penalty on the intercept).
  std::vector<SuccessFeatures> f(4, with_clearance(0.5));
  const SuccessModel m = SuccessModel::fit(SuccessModelKind::Logistic, f, {0.0, 0.2, 0.4, 0.6}, {});
  EXPECT_NEAR(m.predict(f[0]), 0.3, 1e-6);
}

TEST(SuccessModel, RejectsDataItCannotFit) {
  std::vector<SuccessFeatures> f(10, with_clearance(0.5));
  for (SuccessModelKind kind : {SuccessModelKind::Logistic, SuccessModelKind::Forest}) {
    EXPECT_THROW(SuccessModel::fit(kind, f, std::vector<double>(10, 1.0), {}), std::invalid_argument);
    EXPECT_THROW(SuccessModel::fit(kind, f, std::vector<double>(10, 0.0), {}), std::invalid_argument);
  }
  EXPECT_THROW(SuccessModel::fit(SuccessModelKind::Forest, f, std::vector<double>(9, 1.0), {}), std::invalid_argument);
  EXPECT_THROW(SuccessModel::fit(SuccessModelKind::Logistic, {f[0]}, {1.0}, {}), std::invalid_argument);
}

TEST(SuccessModel, SavedAndLoadedPredictsTheSame) {
  std::vector<SuccessFeatures> f;
  std::vector<double> t;
  threshold_rows(f, t, 300);
  for (SuccessModelKind kind : {SuccessModelKind::Logistic, SuccessModelKind::Forest}) {
    const SuccessModel m = SuccessModel::fit(kind, f, t, {});
    const fs::path file = temp_file(std::string(success_model_name(kind)) + ".yaml");
    m.save(file);
    const SuccessModel loaded = SuccessModel::load(file);
    EXPECT_EQ(loaded.kind(), kind);
    for (int i = 0; i < 50; ++i)
      EXPECT_EQ(loaded.predict(f[static_cast<std::size_t>(i)]), m.predict(f[static_cast<std::size_t>(i)]));
    fs::remove(file);
  }
}

/// The key of the InputError that loading `text` as a model file throws.
std::string load_error_key(const std::string& text) {
  const fs::path file = temp_file("bad.yaml");
  std::ofstream(file) << text;
  try {
    SuccessModel::load(file);
  } catch (const InputError& e) {
    fs::remove(file);
    EXPECT_EQ(e.file(), file);
    return e.key();
  }
  fs::remove(file);
  return "(no error)";
}

TEST(SuccessModel, BadFilesNameWhatIsWrong) {
  EXPECT_EQ(load_error_key("%YAML:1.0\nformat: something else\n"), "format");
  EXPECT_EQ(load_error_key("%YAML:1.0\nformat: graspcell success model 1\nkind: svm\n"), "kind");
  EXPECT_EQ(load_error_key("%YAML:1.0\nformat: graspcell success model 1\nkind: forest\nfeatures: [a, b]\n"), "features");
  EXPECT_THROW(SuccessModel::load(temp_file("missing.yaml")), InputError);
}

TEST(RankByModel, ChoosesTheAcceptedCandidateTheModelPrefers) {
  std::vector<SuccessFeatures> f;
  std::vector<double> t;
  threshold_rows(f, t, 400);
  const SuccessModel m = SuccessModel::fit(SuccessModelKind::Logistic, f, t, {});
  PlanResult plan;
  plan.best_per_gripper.assign(2, std::nullopt);
  const double clearance[] = {0.2, 0.9, 0.95, 0.6};
  for (int i = 0; i < 4; ++i) {
    Candidate c;
    c.id = i;
    c.gripper = i % 2;
    c.object = i < 2 ? 0 : 1;
    c.scores.clearance = clearance[i];
    c.score = 1.0 - clearance[i];  // the weighted sum preferred candidate 0
    plan.candidates.push_back(c);
  }
  plan.candidates[2].eliminated = Elimination::Collision;
  plan.best = 0;
  rank_by_model(plan, m);
  ASSERT_TRUE(plan.best);
  EXPECT_EQ(*plan.best, 1);  // 2 scores higher but is eliminated
  EXPECT_EQ(plan.best_per_gripper[0], 0);
  EXPECT_EQ(plan.best_per_gripper[1], 1);
  EXPECT_EQ(plan.best_per_object.at(0), 1);
  EXPECT_EQ(plan.best_per_object.at(1), 3);
  EXPECT_EQ(plan.candidates[2].score, m.predict(success_features(plan.candidates[2].scores, GraspKind::Top)));

  plan.candidates[3].eliminated = Elimination::Pruned;
  EXPECT_THROW(rank_by_model(plan, m), std::invalid_argument);
}

}  // namespace
}  // namespace graspcell
