// Success models fitted with OpenCV's ml module (docs/calibration.md, "Fitted ranker").
#include "rank/success_model.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>

#include <Eigen/Dense>
#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>

#include "core/errors.hpp"
#include "io/io.hpp"

namespace graspcell {

const std::array<const char*, kSuccessFeatureCount> kSuccessFeatureNames = {
    "clearance",           "centroid_distance", "height",             "angle_stddev",
    "clearance_deviation", "surface_contact",   "friction_alignment", "gravity_torque",
    "wrench_quality",      "contact_area",      "grasp_depth",        "side"};

namespace {

/// The first line of a model file: what it is and its format's version.
constexpr const char* kFormat = "graspcell success model 1";

}  // namespace

SuccessFeatures success_features(const CriteriaScores& s, GraspKind kind) {
  return {s.clearance,          s.centroid_distance, s.height,         s.angle_stddev,
          s.clearance_deviation, s.surface_contact,  s.friction_alignment, s.gravity_torque,
          s.wrench_quality,     s.contact_area,      s.grasp_depth,    kind == GraspKind::Side ? 1.0 : 0.0};
}

const char* success_model_name(SuccessModelKind kind) {
  return kind == SuccessModelKind::Logistic ? "logistic" : "forest";
}

/// The fitted model: the logistic coefficients, or the OpenCV forest (OpenCV
/// does not promise that a const predict is free of shared scratch state, so
/// the forest's predictions are serialised).
struct SuccessModel::Impl {
  SuccessModelKind kind = SuccessModelKind::Logistic;
  Eigen::VectorXd coefficients;  ///< logistic: intercept, then one per feature
  cv::Ptr<cv::ml::RTrees> forest;
  mutable std::mutex predicting;
};

SuccessModel::SuccessModel(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}

SuccessModelKind SuccessModel::kind() const { return impl_->kind; }

namespace {

cv::Mat feature_row(const SuccessFeatures& f) {
  cv::Mat row(1, kSuccessFeatureCount, CV_32F);
  for (int k = 0; k < kSuccessFeatureCount; ++k) row.at<float>(0, k) = static_cast<float>(f[static_cast<std::size_t>(k)]);
  return row;
}

/// Logistic regression of soft targets by Newton's method: minimises
/// sum_i logloss(y_i, sigmoid(b + w.x_i)) + l2 / 2 |w|^2. The loss is convex,
/// so the iteration converges from zero; returns [b, w].
Eigen::VectorXd fit_logistic(const std::vector<SuccessFeatures>& features, const std::vector<double>& targets,
                             const SuccessModelParams& p) {
  const int n = static_cast<int>(features.size()), d = kSuccessFeatureCount + 1;
  Eigen::MatrixXd X(n, d);
  Eigen::VectorXd y(n);
  for (int i = 0; i < n; ++i) {
    X(i, 0) = 1.0;
    for (int k = 0; k < kSuccessFeatureCount; ++k) X(i, k + 1) = features[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)];
    y(i) = std::clamp(targets[static_cast<std::size_t>(i)], 0.0, 1.0);
  }
  Eigen::VectorXd penalty = Eigen::VectorXd::Constant(d, p.logistic_l2);
  penalty(0) = 1e-9 * n;  // the intercept is free; a whisker keeps H invertible when every target is 0 or 1
  Eigen::VectorXd w = Eigen::VectorXd::Zero(d);
  for (int iteration = 0; iteration < 100; ++iteration) {
    const Eigen::VectorXd prob = (1.0 + (-(X * w)).array().exp()).inverse().matrix();
    const Eigen::VectorXd gradient = X.transpose() * (prob - y) + penalty.cwiseProduct(w);
    const Eigen::VectorXd curvature = prob.array() * (1.0 - prob.array());
    Eigen::MatrixXd H = X.transpose() * curvature.asDiagonal() * X;
    H.diagonal() += penalty;
    const Eigen::VectorXd step = H.ldlt().solve(gradient);
    w -= step;
    if (step.cwiseAbs().maxCoeff() < 1e-10) break;
  }
  return w;
}

cv::Ptr<cv::ml::RTrees> fit_forest(const std::vector<SuccessFeatures>& features, const std::vector<double>& targets,
                                      const SuccessModelParams& p) {
  cv::Mat samples(static_cast<int>(features.size()), kSuccessFeatureCount, CV_32F);
  cv::Mat responses(samples.rows, 1, CV_32F);
  for (std::size_t i = 0; i < features.size(); ++i) {
    feature_row(features[i]).copyTo(samples.row(static_cast<int>(i)));
    responses.at<float>(static_cast<int>(i), 0) = static_cast<float>(std::clamp(targets[i], 0.0, 1.0));
  }
  cv::Mat types(1, kSuccessFeatureCount + 1, CV_8U, cv::Scalar(cv::ml::VAR_ORDERED));
  const cv::Ptr<cv::ml::TrainData> data =
      cv::ml::TrainData::create(samples, cv::ml::ROW_SAMPLE, responses, cv::noArray(), cv::noArray(), cv::noArray(), types);
  cv::Ptr<cv::ml::RTrees> forest = cv::ml::RTrees::create();
  forest->setMaxDepth(p.forest_depth);
  forest->setMinSampleCount(p.forest_min_samples);
  forest->setRegressionAccuracy(0.0f);
  forest->setUseSurrogates(false);
  forest->setCVFolds(0);
  forest->setActiveVarCount(p.forest_active_features);
  forest->setTermCriteria(cv::TermCriteria(cv::TermCriteria::COUNT, p.forest_trees, 0.0));
  cv::theRNG().state = p.seed;
  forest->train(data);
  return forest;
}

}  // namespace

SuccessModel SuccessModel::fit(SuccessModelKind kind, const std::vector<SuccessFeatures>& features,
                               const std::vector<double>& targets, const SuccessModelParams& params) {
  if (features.size() != targets.size())
    throw std::invalid_argument("SuccessModel::fit: " + std::to_string(features.size()) + " feature rows but " +
                                std::to_string(targets.size()) + " targets");
  if (features.size() < 2) throw std::invalid_argument("SuccessModel::fit: needs at least two rows");
  if (std::all_of(targets.begin(), targets.end(), [&](double t) { return t == targets.front(); }))
    throw std::invalid_argument("SuccessModel::fit: every target is " + std::to_string(targets.front()) +
                                ": nothing to learn");
  auto impl = std::make_shared<Impl>();
  impl->kind = kind;
  if (kind == SuccessModelKind::Logistic)
    impl->coefficients = fit_logistic(features, targets, params);
  else
    impl->forest = fit_forest(features, targets, params);
  return SuccessModel(std::move(impl));
}

double SuccessModel::predict(const SuccessFeatures& features) const {
  if (impl_->kind == SuccessModelKind::Logistic) {
    const Eigen::VectorXd& w = impl_->coefficients;
    double z = w(0);
    for (int k = 0; k < kSuccessFeatureCount; ++k) z += w(k + 1) * features[static_cast<std::size_t>(k)];
    return 1.0 / (1.0 + std::exp(-z));
  }
  const cv::Mat row = feature_row(features);
  const std::lock_guard<std::mutex> lock(impl_->predicting);
  return std::clamp(static_cast<double>(impl_->forest->predict(row)), 0.0, 1.0);
}

void SuccessModel::save(const std::filesystem::path& file) const {
  write_atomically(file, [&](const std::filesystem::path& tmp) {
    cv::FileStorage fs(tmp.string(), cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
    fs << "format" << kFormat;
    fs << "kind" << success_model_name(impl_->kind);
    fs << "features" << "[";
    for (const char* name : kSuccessFeatureNames) fs << name;
    fs << "]";
    if (impl_->kind == SuccessModelKind::Logistic) {
      fs << "intercept" << impl_->coefficients(0);
      fs << "coefficients" << "{";
      for (int k = 0; k < kSuccessFeatureCount; ++k) fs << kSuccessFeatureNames[static_cast<std::size_t>(k)] << impl_->coefficients(k + 1);
      fs << "}";
    } else {
      fs << "forest" << "{";
      impl_->forest->write(fs);
      fs << "}";
    }
  });
}

SuccessModel SuccessModel::load(const std::filesystem::path& file) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(file, error)) throw InputError(file, 0, "", "no such file");
  cv::FileStorage fs;
  try {
    if (!fs.open(file.string(), cv::FileStorage::READ)) throw InputError(file, 0, "", "cannot read the success model");
  } catch (const cv::Exception& e) {
    throw InputError(file, 0, "", "not a success model file: " + e.msg);
  }
  if (static_cast<std::string>(fs["format"]) != kFormat)
    throw InputError(file, 0, "format", std::string("must be '") + kFormat + "' (a file graspcell calibrate --ranker-out wrote)");
  auto impl = std::make_shared<Impl>();
  const std::string kind = static_cast<std::string>(fs["kind"]);
  if (kind == "logistic") impl->kind = SuccessModelKind::Logistic;
  else if (kind == "forest") impl->kind = SuccessModelKind::Forest;
  else throw InputError(file, 0, "kind", "must be logistic or forest, got '" + kind + "'");
  const cv::FileNode names = fs["features"];
  bool same = names.isSeq() && static_cast<int>(names.size()) == kSuccessFeatureCount;
  for (int k = 0; same && k < kSuccessFeatureCount; ++k)
    same = static_cast<std::string>(names[k]) == kSuccessFeatureNames[static_cast<std::size_t>(k)];
  if (!same) throw InputError(file, 0, "features", "must list this graspcell's features (clearance, ..., side) in order");
  if (impl->kind == SuccessModelKind::Logistic) {
    const cv::FileNode intercept = fs["intercept"], coefficients = fs["coefficients"];
    if (!intercept.isReal()) throw InputError(file, 0, "intercept", "must be a number");
    impl->coefficients.resize(kSuccessFeatureCount + 1);
    impl->coefficients(0) = static_cast<double>(intercept);
    for (int k = 0; k < kSuccessFeatureCount; ++k) {
      const char* name = kSuccessFeatureNames[static_cast<std::size_t>(k)];
      const cv::FileNode c = coefficients[name];
      if (!c.isReal()) throw InputError(file, 0, std::string("coefficients.") + name, "must be a number");
      impl->coefficients(k + 1) = static_cast<double>(c);
    }
  } else {
    try {
      impl->forest = cv::Algorithm::read<cv::ml::RTrees>(fs["forest"]);
    } catch (const cv::Exception& e) {
      throw InputError(file, 0, "forest", "unreadable: " + e.msg);
    }
    if (!impl->forest || !impl->forest->isTrained() || impl->forest->getVarCount() != kSuccessFeatureCount)
      throw InputError(file, 0, "forest", "is not a trained forest of " + std::to_string(kSuccessFeatureCount) + " features");
  }
  return SuccessModel(std::move(impl));
}

void rank_by_model(PlanResult& plan, const SuccessModel& model) {
  for (const Candidate& c : plan.candidates)
    if (c.eliminated == Elimination::Pruned)
      throw std::invalid_argument("rank_by_model: candidate " + std::to_string(c.id) + " was pruned; plan exhaustively");
  const auto better = [&](const std::optional<int>& best, const Candidate& c) {
    return !best || c.score > plan.candidates[static_cast<std::size_t>(*best)].score;
  };
  plan.best.reset();
  for (auto& b : plan.best_per_gripper) b.reset();
  for (auto& [object, b] : plan.best_per_object) b.reset();
  for (Candidate& c : plan.candidates) {
    if (c.bound) continue;
    c.score = model.predict(success_features(c.scores, c.kind));
    if (c.eliminated) continue;
    if (better(plan.best, c)) plan.best = c.id;
    std::optional<int>& g = plan.best_per_gripper[static_cast<std::size_t>(c.gripper)];
    if (better(g, c)) g = c.id;
    std::optional<int>& o = plan.best_per_object[c.object];
    if (better(o, c)) o = c.id;
  }
}

}  // namespace graspcell
