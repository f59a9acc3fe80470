// report.html from a hand-built experiment folder.
#include <unistd.h>

#include <gtest/gtest.h>

#include "../cli/cli_harness.hpp"
#include "core/stats.hpp"
#include "report/svg.hpp"
#include "report_dir.hpp"

namespace graspcell {
namespace {
namespace fs = std::filesystem;
using testing::slurp;

long count(const std::string& text, const std::string& what) {
  long n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

TEST(Report, Base64AndEscaping) {
  EXPECT_EQ(base64(""), "");
  EXPECT_EQ(base64("M"), "TQ==");
  EXPECT_EQ(base64("Ma"), "TWE=");
  EXPECT_EQ(base64("Man"), "TWFu");
  EXPECT_EQ(base64(std::string("\xff\x00\x10", 3)), "/wAQ");
  EXPECT_EQ(escape_html("<a href=\"x\">&'</a>"), "&lt;a href=&quot;x&quot;&gt;&amp;&#39;&lt;/a&gt;");
}

class ReportDir : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::make_temp_dir("report");
    testing::make_report_dir(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(ReportDir, HasEverySectionImagesAndNoScript) {
  const ResultRows rows = read_results({dir_ / "results.jsonl"});
  const nlohmann::json cal = read_json(dir_ / "calibration.json");
  check_calibration(cal, dir_ / "calibration.json");
  const std::string html = report_html(rows, cal, ReportOptions{});
  for (const char* id : kReportSections) EXPECT_EQ(count(html, std::string("<section id=\"") + id + "\""), 1) << id;
  EXPECT_EQ(count(html, "data:image/png;base64,"), 6);  // one per scene row with an overlay
  EXPECT_EQ(count(html, "<script"), 0);
  EXPECT_EQ(count(html, "src=\"http"), 0);
  EXPECT_EQ(count(html, "href=\"http"), 0);
  EXPECT_EQ(count(html, "pile <3>"), 0);
  EXPECT_GE(count(html, "pile &lt;3&gt; &amp; &quot;bag&quot;"), 1);
  EXPECT_EQ(count(html, "<div class=\"card "), 12);
  // Failures first in the gallery.
  const std::size_t gallery = html.find("<section id=\"gallery\"");
  const std::size_t first_success = html.find("card success", gallery);
  const std::size_t last_failure = html.rfind("card failure");
  ASSERT_NE(last_failure, std::string::npos);
  ASSERT_NE(first_success, std::string::npos);
  EXPECT_LT(last_failure, first_success);
  EXPECT_EQ(html, report_html(rows, cal, ReportOptions{}));
  // The fitted ranker's reliability diagram: a line per success model.
  const std::size_t reliability = html.find("<section id=\"reliability\"");
  const std::string section = html.substr(reliability, html.find("</section>", reliability) - reliability);
  ASSERT_TRUE(cal.contains("ranker"));
  EXPECT_EQ(count(section, "<polyline"), static_cast<int>(cal["ranker"]["models"].size()));
  EXPECT_EQ(count(section, "<tr><th>logistic</th>"), 1);
  EXPECT_EQ(count(section, "<tr><th>forest</th>"), 1);
}

TEST_F(ReportDir, WithoutCalibrationSaysSo) {
  const std::string html = report_html(read_results({dir_ / "results.jsonl"}), std::nullopt, ReportOptions{});
  for (const char* id : kReportSections) EXPECT_EQ(count(html, std::string("<section id=\"") + id + "\""), 1) << id;
  EXPECT_GE(count(html, "No calibration.json"), 1);
  EXPECT_EQ(count(html, "No fitted ranker"), 1);
}

TEST_F(ReportDir, CommandWritesTheFileAndRejectsBadInput) {
  testing::Result r = testing::run_graspcell("report " + dir_.string(), dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string html = slurp(dir_ / "report.html");
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_EQ(count(html, "data:image/png;base64,"), 6);

  fs::remove(dir_ / "report.html");
  {
    std::ofstream out(dir_ / "bad.json");
    out << "{\"top1_hand\": 1}\n";
  }
  r = testing::run_graspcell("report " + dir_.string() + " --calibration " + (dir_ / "bad.json").string(), dir_);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("bad.json"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "report.html"));

  fs::remove(dir_ / "results.jsonl");
  r = testing::run_graspcell("report " + dir_.string(), dir_);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("results.jsonl"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "report.html"));
}

/// Candidate c of `scene`, clearance 0.1 c (the rows' score orders by it), a
/// verdict of `successes` in `trials` (failures dropped during lift), its
/// single trial failed; trials = 0: a single trial that lifted.
testing::RowSpec judged(const std::string& scene, int c, int trials, int successes) {
  testing::RowSpec r;
  r.scene = scene;
  r.candidate = c;
  r.criteria[0] = 0.1 * c;
  r.success = trials == 0;
  r.verdict_trials = trials;
  r.verdict_successes = successes;
  return r;
}

// Scene a: p_success 1/4, 3/4, 2/4 at clearance 0.1, 0.2, 0.3; scene b: a
// single trial that lifted at 0.1, 4/4 at 0.4, 2/8 at 0.6. The experiment's
// ranking chooses a/3 (0.5) and b/6 (0.25): top-1 37.5 %, random (0.5 + 0.75)
// / 2 = 62.5 %, oracle (0.75 + 1) / 2 = 87.5 %. Lift trials: 12 + 13 = 25, 13
// lifted; the chosen ones' 4 + 8 = 12, 4 lifted, 8 dropped during lift.
TEST(Report, VerdictsAreMeanPSuccessTheirTrialsAndFailures) {
  const fs::path dir = testing::make_temp_dir("report_verdicts");
  testing::RowSpec refined = judged("b", 6, 8, 2);
  refined.verdict_refined = 3;  // three of its dropped trials were refined after an unstable run
  testing::write_rows(dir / "results.jsonl", {judged("a", 1, 4, 1), judged("a", 2, 4, 3), judged("a", 3, 4, 2),
                                              judged("b", 1, 0, 0), judged("b", 4, 4, 4), refined});
  const std::string html = report_html(read_results({dir / "results.jsonl"}), std::nullopt, ReportOptions{});
  fs::remove_all(dir);
  const auto [lo, hi] = wilson_interval(0.75, 2);
  const std::string top1 = "37.5 % [" + svg::fixed(100 * lo, 1) + " %, " + svg::fixed(100 * hi, 1) + " %]";
  EXPECT_GE(count(html, "(mean p_success)</th><td>" + top1), 1) << top1;
  EXPECT_GE(count(html, "<td>62.5 % / 87.5 %</td>"), 1);
  EXPECT_EQ(count(html, "<tr><th>candidates with a robust verdict</th><td>5: 24 perturbed trials (50.0 % lifted)"), 1);
  EXPECT_EQ(count(html, "after an unstable run / still unstable</th><td>3 / 0</td>"), 1);
  const std::size_t failures = html.find("<section id=\"failures\"");
  ASSERT_NE(failures, std::string::npos);
  const std::string table = html.substr(failures, html.find("</section>", failures) - failures);
  EXPECT_EQ(count(table, "<tr><th>lift trials</th><td>25</td><td>12</td></tr>"), 1) << table;
  EXPECT_EQ(count(table, "<tr><th>lifted</th><td>13 (52.0 %)</td><td>4 (33.3 %)</td></tr>"), 1) << table;
  EXPECT_EQ(count(table, "<tr><th>dropped during lift</th><td>12 (48.0 %)</td><td>8 (66.7 %)</td></tr>"), 1) << table;
  // Gallery: b/6 (0.25) before a/3 (0.5, which lifts: p_success >= 0.5).
  const std::size_t gallery = html.find("<section id=\"gallery\"");
  const std::size_t b6 = html.find("lifted in 2 of 8 perturbed trials", gallery);
  const std::size_t a3 = html.find("lifted in 2 of 4 perturbed trials", gallery);
  ASSERT_NE(b6, std::string::npos);
  ASSERT_NE(a3, std::string::npos);
  EXPECT_LT(b6, a3);
  EXPECT_EQ(count(html, "<div class=\"card failure\">"), 1);
  EXPECT_EQ(count(html, "<div class=\"card success\">"), 1);
  const auto [lo8, hi8] = wilson_interval(2, 8);
  EXPECT_GE(count(html, "p_success 0.25 [" + svg::fixed(lo8, 2) + ", " + svg::fixed(hi8, 2) + "]"), 1);
  EXPECT_GE(count(html, "<dt>failures</dt><dd>dropped during lift 6</dd>"), 1);
}

}  // namespace
}  // namespace graspcell
