#pragma once
/// report.html: one self-contained page (inline CSS and SVG, images as data:
/// URIs, no script) of an experiment's rows and calibration
/// (docs/calibration.md, Report).
#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "calibrate/calibrate.hpp"

namespace graspcell {

struct ReportOptions {
  std::string title = "graspcell report";
  int gallery = 60;           ///< scenes in the gallery, failures first
  int scatter_points = 4000;  ///< at most this many points in the scatter (every k-th row beyond)
};

/// The ids of the page's sections, in order.
inline constexpr const char* kReportSections[] = {"summary",     "success-by-object-kind", "success-by-gripper",
                                                  "failures",    "calibration",            "reliability",
                                                  "rank-vs-lift", "weights",               "gallery"};

/// Throws InputError (file, key) unless `calibration` has the fields the
/// report reads (calibration_to_json's form).
void check_calibration(const nlohmann::json& calibration, const std::filesystem::path& file);

/// The page. Overlay images named by scene rows are read and embedded; a
/// missing or unreadable one is drawn from the row instead.
std::string report_html(const ResultRows& rows, const std::optional<nlohmann::json>& calibration,
                        const ReportOptions& options);

/// Text safe in HTML element content and attribute values.
std::string escape_html(const std::string& text);

/// RFC 4648 base64 of bytes.
std::string base64(const std::string& bytes);

}  // namespace graspcell
