#pragma once
/// Interval estimates shared by the verdicts and the calibration figures.
#include <utility>

namespace graspcell {

/// The normal quantile of a two-sided 95 % interval.
inline constexpr double kZ95 = 1.959963984540054;

/// Wilson score interval of `successes` in `trials` at normal quantile `z`:
/// {lo, hi} within [0, 1]; {NaN, NaN} when trials is not > 0.
std::pair<double, double> wilson_interval(double successes, double trials, double z = kZ95);

}  // namespace graspcell
