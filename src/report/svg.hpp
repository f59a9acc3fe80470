#pragma once
// Inline SVG charts of the report (internal to graspcell_report).
#include <string>
#include <vector>

namespace graspcell::svg {

/// One bar series: a value per category, optional 95 % whiskers (NaN: none).
struct Series {
  std::string name;
  std::string colour;  ///< CSS colour
  std::vector<double> value, lo, hi;
};

/// Vertical grouped bars over categories, y from 0 to y_max, with whiskers
/// and a legend. `percent` labels the axis in %.
std::string bar_chart(const std::string& title, const std::vector<std::string>& categories,
                      const std::vector<Series>& series, double y_max, bool percent);

/// One scatter point.
struct Point {
  double x = 0, y = 0;
  bool good = false;  ///< drawn in the "good" colour
};

/// Scatter of points, axes labelled, x range fitted to the data, y in [0, 1].
std::string scatter(const std::string& title, const std::string& x_label, const std::string& y_label,
                    const std::vector<Point>& points, const std::string& good_label, const std::string& bad_label);

/// One line of a reliability diagram: per bin, mean predicted success (x)
/// against mean observed success (y), both in [0, 1], and its row count.
struct Calibration {
  std::string name;
  std::string colour;  ///< CSS colour
  std::vector<double> predicted, observed;
  std::vector<int> rows;
};

/// Reliability diagram: observed vs predicted success on [0, 1] x [0, 1],
/// the diagonal (perfect calibration) dashed, a marker per non-empty bin
/// whose area grows with its rows, and a legend.
std::string reliability_diagram(const std::string& title, const std::vector<Calibration>& lines);

/// Small horizontal bars of named values in [0, 1] (a candidate's criteria).
std::string mini_bars(const std::vector<std::string>& names, const std::vector<double>& values);

/// A number with `decimals` decimals ("–" for NaN).
std::string fixed(double v, int decimals);

}  // namespace graspcell::svg
