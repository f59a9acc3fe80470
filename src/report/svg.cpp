#include "report/svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "report/report.hpp"

namespace graspcell::svg {

std::string fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "&#8211;";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

namespace {

std::string n(double v) { return fixed(v, 1); }

std::string text(double x, double y, const std::string& content, const std::string& extra = "") {
  return "<text x=\"" + n(x) + "\" y=\"" + n(y) + "\"" + (extra.empty() ? "" : " " + extra) + ">" +
         escape_html(content) + "</text>";
}

std::string open_svg(double w, double h, const std::string& title) {
  return "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " + n(w) + " " + n(h) + "\" width=\"" + n(w) +
         "\" height=\"" + n(h) + "\" role=\"img\" aria-label=\"" + escape_html(title) + "\"><title>" +
         escape_html(title) + "</title>";
}

}  // namespace

std::string bar_chart(const std::string& title, const std::vector<std::string>& categories,
                      const std::vector<Series>& series, double y_max, bool percent) {
  const double left = 48, right = 12, top = 28, bottom = 64;
  std::size_t longest = 0;
  for (const std::string& c : categories) longest = std::max(longest, c.size());
  const double group_w = std::max({48.0, 22.0 * static_cast<double>(series.size()) + 18.0,
                                   6.5 * static_cast<double>(longest) + 8.0});
  const double plot_w = std::max(320.0, group_w * static_cast<double>(categories.size()));
  const double plot_h = 180;
  double legend_w = 0;
  for (const Series& sr : series) legend_w += 24 + 7.0 * static_cast<double>(sr.name.size());
  const double w = std::max(left + plot_w + right, left + legend_w + right), h = top + plot_h + bottom;
  const auto y_of = [&](double v) { return top + plot_h * (1.0 - std::clamp(v / y_max, 0.0, 1.0)); };
  std::string s = open_svg(w, h, title);
  for (int t = 0; t <= 4; ++t) {
    const double v = y_max * t / 4.0, y = y_of(v);
    s += "<line x1=\"" + n(left) + "\" x2=\"" + n(left + plot_w) + "\" y1=\"" + n(y) + "\" y2=\"" + n(y) +
         "\" class=\"grid\"/>";
    s += text(left - 6, y + 4, percent ? fixed(100 * v, 0) + " %" : fixed(v, 2), "text-anchor=\"end\" class=\"tick\"");
  }
  const double slot = plot_w / static_cast<double>(std::max<std::size_t>(categories.size(), 1));
  const double bar_w = std::min(22.0, (slot - 12) / static_cast<double>(std::max<std::size_t>(series.size(), 1)));
  for (std::size_t c = 0; c < categories.size(); ++c) {
    const double x0 = left + slot * static_cast<double>(c) + (slot - bar_w * static_cast<double>(series.size())) / 2;
    for (std::size_t k = 0; k < series.size(); ++k) {
      const Series& sr = series[k];
      const double v = sr.value[c];
      if (!std::isfinite(v)) continue;
      const double x = x0 + bar_w * static_cast<double>(k);
      s += "<rect x=\"" + n(x) + "\" y=\"" + n(y_of(v)) + "\" width=\"" + n(bar_w - 2) + "\" height=\"" +
           n(top + plot_h - y_of(v)) + "\" fill=\"" + sr.colour + "\"><title>" + escape_html(sr.name) + ", " +
           escape_html(categories[c]) + ": " + (percent ? fixed(100 * v, 1) + " %" : fixed(v, 3)) + "</title></rect>";
      if (c < sr.lo.size() && std::isfinite(sr.lo[c]) && std::isfinite(sr.hi[c])) {
        const double xm = x + (bar_w - 2) / 2, ylo = y_of(sr.lo[c]), yhi = y_of(sr.hi[c]);
        s += "<path class=\"whisker\" d=\"M" + n(xm) + " " + n(ylo) + "V" + n(yhi) + "M" + n(xm - 3) + " " + n(ylo) +
             "h6M" + n(xm - 3) + " " + n(yhi) + "h6\"/>";
      }
    }
    s += text(left + slot * (static_cast<double>(c) + 0.5), top + plot_h + 16, categories[c],
              "text-anchor=\"middle\" class=\"label\"");
  }
  s += "<line x1=\"" + n(left) + "\" x2=\"" + n(left + plot_w) + "\" y1=\"" + n(top + plot_h) + "\" y2=\"" +
       n(top + plot_h) + "\" class=\"axis\"/>";
  double lx = left;
  for (const Series& sr : series) {
    s += "<rect x=\"" + n(lx) + "\" y=\"" + n(h - 22) + "\" width=\"10\" height=\"10\" fill=\"" + sr.colour + "\"/>";
    s += text(lx + 14, h - 13, sr.name, "class=\"label\"");
    lx += 24 + 7.0 * static_cast<double>(sr.name.size());
  }
  s += text(left, 16, title, "class=\"chart-title\"");
  return s + "</svg>";
}

std::string scatter(const std::string& title, const std::string& x_label, const std::string& y_label,
                    const std::vector<Point>& points, const std::string& good_label, const std::string& bad_label) {
  const double left = 52, right = 16, top = 28, bottom = 56, plot_w = 520, plot_h = 300;
  const double w = left + plot_w + right, h = top + plot_h + bottom;
  double x_min = 0, x_max = 1;
  if (!points.empty()) {
    x_min = x_max = points.front().x;
    for (const Point& p : points) {
      x_min = std::min(x_min, p.x);
      x_max = std::max(x_max, p.x);
    }
    const double pad = std::max(0.02, 0.05 * (x_max - x_min));
    x_min = std::max(0.0, x_min - pad);
    x_max = std::min(1.0, x_max + pad);
    if (x_max <= x_min) x_max = x_min + 0.01;
  }
  const auto px = [&](double x) { return left + plot_w * (x - x_min) / (x_max - x_min); };
  const auto py = [&](double y) { return top + plot_h * (1.0 - std::clamp(y, 0.0, 1.0)); };
  std::string s = open_svg(w, h, title);
  for (int t = 0; t <= 4; ++t) {
    const double y = py(t / 4.0), xv = x_min + (x_max - x_min) * t / 4.0;
    s += "<line x1=\"" + n(left) + "\" x2=\"" + n(left + plot_w) + "\" y1=\"" + n(y) + "\" y2=\"" + n(y) +
         "\" class=\"grid\"/>";
    s += text(left - 6, y + 4, fixed(t / 4.0, 2), "text-anchor=\"end\" class=\"tick\"");
    s += text(px(xv), top + plot_h + 16, fixed(xv, 2), "text-anchor=\"middle\" class=\"tick\"");
  }
  s += "<rect x=\"" + n(left) + "\" y=\"" + n(top) + "\" width=\"" + n(plot_w) + "\" height=\"" + n(plot_h) +
       "\" class=\"frame\"/>";
  for (const bool good : {false, true}) {
    s += std::string("<g class=\"") + (good ? "pt-good" : "pt-bad") + "\">";
    for (const Point& p : points) {
      if (p.good != good) continue;
      s += "<circle cx=\"" + n(px(p.x)) + "\" cy=\"" + n(py(p.y)) + "\" r=\"2.5\"/>";
    }
    s += "</g>";
  }
  s += text(left + plot_w / 2, h - 22, x_label, "text-anchor=\"middle\" class=\"label\"");
  s += text(14, top + plot_h / 2, y_label,
            "text-anchor=\"middle\" class=\"label\" transform=\"rotate(-90 14 " + n(top + plot_h / 2) + ")\"");
  s += "<circle cx=\"" + n(left + 6) + "\" cy=\"" + n(h - 8) + "\" r=\"4\" class=\"pt-good-l\"/>";
  s += text(left + 14, h - 4, good_label, "class=\"label\"");
  s += "<circle cx=\"" + n(left + 126) + "\" cy=\"" + n(h - 8) + "\" r=\"4\" class=\"pt-bad-l\"/>";
  s += text(left + 134, h - 4, bad_label, "class=\"label\"");
  s += text(left, 16, title, "class=\"chart-title\"");
  return s + "</svg>";
}

std::string reliability_diagram(const std::string& title, const std::vector<Calibration>& lines) {
  const double left = 52, right = 16, top = 28, bottom = 56, plot = 320;
  const double w = left + plot + right, h = top + plot + bottom;
  const auto px = [&](double x) { return left + plot * std::clamp(x, 0.0, 1.0); };
  const auto py = [&](double y) { return top + plot * (1.0 - std::clamp(y, 0.0, 1.0)); };
  std::string s = open_svg(w, h, title);
  for (int t = 0; t <= 4; ++t) {
    const double v = t / 4.0;
    s += "<line x1=\"" + n(left) + "\" x2=\"" + n(left + plot) + "\" y1=\"" + n(py(v)) + "\" y2=\"" + n(py(v)) +
         "\" class=\"grid\"/>";
    s += text(left - 6, py(v) + 4, fixed(v, 2), "text-anchor=\"end\" class=\"tick\"");
    s += text(px(v), top + plot + 16, fixed(v, 2), "text-anchor=\"middle\" class=\"tick\"");
  }
  s += "<rect x=\"" + n(left) + "\" y=\"" + n(top) + "\" width=\"" + n(plot) + "\" height=\"" + n(plot) +
       "\" class=\"frame\"/>";
  s += "<line x1=\"" + n(px(0)) + "\" y1=\"" + n(py(0)) + "\" x2=\"" + n(px(1)) + "\" y2=\"" + n(py(1)) +
       "\" class=\"axis\" stroke-dasharray=\"4 3\"/>";
  int most = 1;
  for (const Calibration& line : lines)
    for (int r : line.rows) most = std::max(most, r);
  for (std::size_t l = 0; l < lines.size(); ++l) {
    const Calibration& line = lines[l];
    std::string path;
    for (std::size_t b = 0; b < line.rows.size(); ++b) {
      if (line.rows[b] == 0) continue;
      path += (path.empty() ? "" : " ") + n(px(line.predicted[b])) + "," + n(py(line.observed[b]));
      const double r = 2.0 + 5.0 * std::sqrt(static_cast<double>(line.rows[b]) / most);
      s += "<circle cx=\"" + n(px(line.predicted[b])) + "\" cy=\"" + n(py(line.observed[b])) + "\" r=\"" + n(r) +
           "\" fill=\"" + line.colour + "\" fill-opacity=\"0.6\"><title>" + line.name + ": " +
           std::to_string(line.rows[b]) + " rows, predicted " + fixed(line.predicted[b], 2) + ", observed " +
           fixed(line.observed[b], 2) + "</title></circle>";
    }
    s += "<polyline points=\"" + path + "\" fill=\"none\" stroke=\"" + line.colour + "\" stroke-width=\"1.5\"/>";
    const double lx = left + 120.0 * static_cast<double>(l);
    s += "<rect x=\"" + n(lx) + "\" y=\"" + n(h - 14) + "\" width=\"10\" height=\"10\" fill=\"" + line.colour + "\"/>";
    s += text(lx + 14, h - 5, line.name, "class=\"label\"");
  }
  s += text(left + plot / 2, h - 24, "predicted success (held out)", "text-anchor=\"middle\" class=\"label\"");
  s += text(14, top + plot / 2, "observed success",
            "text-anchor=\"middle\" class=\"label\" transform=\"rotate(-90 14 " + n(top + plot / 2) + ")\"");
  s += text(left, 16, title, "class=\"chart-title\"");
  return s + "</svg>";
}

std::string mini_bars(const std::vector<std::string>& names, const std::vector<double>& values) {
  const double label_w = 120, bar_w = 110, row_h = 13;
  const double w = label_w + bar_w + 40, h = row_h * static_cast<double>(names.size()) + 4;
  std::string s = open_svg(w, h, "criteria of the chosen grasp");
  for (std::size_t i = 0; i < names.size(); ++i) {
    const double y = 2 + row_h * static_cast<double>(i);
    const double v = std::isfinite(values[i]) ? std::clamp(values[i], 0.0, 1.0) : 0.0;
    s += text(label_w - 4, y + 10, names[i], "text-anchor=\"end\" class=\"tick\"");
    s += "<rect x=\"" + n(label_w) + "\" y=\"" + n(y + 2) + "\" width=\"" + n(bar_w) + "\" height=\"9\" class=\"track\"/>";
    s += "<rect x=\"" + n(label_w) + "\" y=\"" + n(y + 2) + "\" width=\"" + n(bar_w * v) + "\" height=\"9\" class=\"fill\"/>";
    s += text(label_w + bar_w + 4, y + 10, fixed(values[i], 2), "class=\"tick\"");
  }
  return s + "</svg>";
}

}  // namespace graspcell::svg
