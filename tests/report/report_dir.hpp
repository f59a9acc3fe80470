#pragma once
// A hand-built experiment folder for the report tests: results.jsonl with
// scene rows (half of them with an overlay image) and calibration.json.
#include <opencv2/imgproc.hpp>

#include "../calibrate/rows.hpp"
#include "io/io.hpp"
#include "report/report.hpp"

namespace graspcell::testing {

inline void make_report_dir(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir / "scenes");
  std::vector<RowSpec> rows = height_decides(12, 4, 21);
  rows[4].object_kind = "mesh";  // a third kind, one scene
  rows[4].scene = rows[5].scene = rows[6].scene = rows[7].scene = "pile <3> & \"bag\"";  // scene_1, must be escaped
  std::vector<nlohmann::json> scenes;
  for (int s = 0; s < 12; s += 2) {
    const std::string id = "scene_" + std::to_string(s);
    cv::Mat image(60, 80, CV_8UC3, cv::Scalar(40, 40, 40));
    cv::circle(image, {40, 30}, 20, cv::Scalar(0, 200, 0), -1);
    std::filesystem::create_directories(dir / "scenes" / id);
    write_image(dir / "scenes" / id / "overlay.png", image);
    scenes.push_back({{"type", "scene"}, {"key", id + "/scene"}, {"scene", id}, {"overlay", "scenes/" + id + "/overlay.png"}});
  }
  write_rows(dir / "results.jsonl", rows, scenes);
  CalibrationOptions options;
  options.bootstrap = 100;
  const Calibration c = calibrate(read_results({dir / "results.jsonl"}), CriterionWeights{}, options);
  write_json(dir / "calibration.json", calibration_to_json(c));
}

}  // namespace graspcell::testing
