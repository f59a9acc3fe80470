// report.html in headless Chromium (Debian's chromium): it loads without
// console errors, its DOM has every section, and a screenshot renders.
// Skipped when /usr/bin/chromium is absent (tools/test installs it).
#include <unistd.h>

#include <gtest/gtest.h>

#include "../cli/cli_harness.hpp"
#include "report_dir.hpp"

namespace graspcell {
namespace {
namespace fs = std::filesystem;
using testing::slurp;

const char* kChromium = "/usr/bin/chromium";

class Chromium : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kChromium)) GTEST_SKIP() << kChromium << " not installed (tools/test installs it)";
    char pattern[] = "/tmp/graspcell_chromium_XXXXXX";
    ASSERT_NE(::mkdtemp(pattern), nullptr);
    dir_ = pattern;
    testing::make_report_dir(dir_);
    const ResultRows rows = read_results({dir_ / "results.jsonl"});
    write_text(dir_ / "report.html", report_html(rows, read_json(dir_ / "calibration.json"), ReportOptions{}));
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  /// chromium --headless with a private profile; `args` before the URL.
  int chromium(const std::string& args, const fs::path& out, const fs::path& log) {
    std::vector<std::string> argv = {"env", "HOME=" + dir_.string(), "timeout", "120", kChromium, "--headless",
                                     "--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-dev-shm-usage",
                                     "--user-data-dir=" + (dir_ / "profile").string(), "--enable-logging=stderr",
                                     "--v=0"};
    for (const std::string& a : testing::split_args(args)) argv.push_back(a);
    argv.push_back("file://" + (dir_ / "report.html").string());
    return testing::spawn(argv, out, log).wait();
  }
  fs::path dir_;
};

TEST_F(Chromium, LoadsWithoutErrorsAndShowsEverySection) {
  ASSERT_EQ(chromium("--dump-dom", dir_ / "dom.html", dir_ / "dom.log"), 0) << slurp(dir_ / "dom.log");
  const std::string dom = slurp(dir_ / "dom.html"), log = slurp(dir_ / "dom.log");
  for (const char* id : kReportSections) EXPECT_NE(dom.find(std::string("id=\"") + id + "\""), std::string::npos) << id;
  EXPECT_NE(dom.find("<svg"), std::string::npos);
  EXPECT_EQ(log.find("Uncaught"), std::string::npos) << log;
  EXPECT_EQ(log.find("ERROR:CONSOLE"), std::string::npos) << log;
  EXPECT_EQ(log.find("Not allowed to load"), std::string::npos) << log;
}

TEST_F(Chromium, ScreenshotIsANonEmptyPng) {
  const fs::path png = dir_ / "shot.png";
  ASSERT_EQ(chromium("--window-size=1200,2400 --screenshot=" + png.string(), dir_ / "shot.out", dir_ / "shot.log"), 0)
      << slurp(dir_ / "shot.log");
  const std::string bytes = slurp(png);
  ASSERT_GT(bytes.size(), 10000u) << slurp(dir_ / "shot.log");
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
}

}  // namespace
}  // namespace graspcell
