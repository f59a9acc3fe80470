// report.html from a hand-built experiment folder.
#include <unistd.h>

#include <gtest/gtest.h>

#include "../cli/cli_harness.hpp"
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
}

TEST_F(ReportDir, WithoutCalibrationSaysSo) {
  const std::string html = report_html(read_results({dir_ / "results.jsonl"}), std::nullopt, ReportOptions{});
  for (const char* id : kReportSections) EXPECT_EQ(count(html, std::string("<section id=\"") + id + "\""), 1) << id;
  EXPECT_GE(count(html, "No calibration.json"), 1);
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

}  // namespace
}  // namespace graspcell
