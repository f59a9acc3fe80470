#pragma once
/// The fit's objectives on one scene's choice set (internal to
/// graspcell_calibrate; docs/calibration.md, Method). Targets are expected
/// successes in [0, 1]: a verdict's p_success, or a single trial's 1 or 0.
#include <vector>

#include "calibrate/calibrate.hpp"

namespace graspcell::fitting {

/// One training scene: each choosable row's normalised criteria and expected success.
struct ChoiceProblem {
  std::vector<CriterionVector> x;
  std::vector<double> success;  ///< expected_success of each row, in [0, 1]
  bool mixed = false;           ///< the rows' expected successes differ (else the scene carries no signal)
};

/// Exact top-1 of `weights` on the problem: the expected success of the
/// highest-scoring row (ties to the first), and the smoothed top-1 that breaks
/// its plateaus: the expected success of a softmax choice at `temperature`
/// (score units), Σ y_i e_i / Σ e_i with e_i = exp((s_i - s_best) / temperature).
struct Top1 {
  double exact = 0.0;
  double smooth = 0.0;
};
/// `scratch`: working storage, resized here; reuse one across calls to spare
/// the fit's inner loops an allocation per scene.
Top1 top1(const ChoiceProblem& problem, const CriterionWeights& weights, double temperature,
          std::vector<double>& scratch);

/// The listwise logistic start's log-likelihood on the problem: log of the
/// expected success of a softmax(v · x) choice, log Σ_i y_i p_i with
/// p_i ∝ exp(v · x_i). Defined when some y_i > 0.
double listwise_log_likelihood(const ChoiceProblem& problem, const CriterionVector& v);

/// Adds the gradient of listwise_log_likelihood with respect to v to `grad`:
/// Σ_i (y_i e_i / Σ_j y_j e_j - e_i / Σ_j e_j) x_i with e_i = exp(v · x_i).
/// `scratch` as for top1.
void add_listwise_gradient(const ChoiceProblem& problem, const CriterionVector& v, CriterionVector& grad,
                           std::vector<double>& scratch);

}  // namespace graspcell::fitting
