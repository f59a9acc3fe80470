#include "cli/compare_command.hpp"

#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "calibrate/calibrate.hpp"
#include "core/errors.hpp"
#include "io/io.hpp"

namespace graspcell {
namespace fs = std::filesystem;

namespace {

/// A run given as its directory means the results.jsonl in it.
fs::path results_file(const fs::path& run) { return fs::is_directory(run) ? run / "results.jsonl" : run; }

std::string line(const std::string& name, const AgreementCounts& c) {
  char buf[256];
  int n = std::snprintf(buf, sizeof buf, "  %-24s %5d trials, same success %5.1f %%, lifted %d / %d", name.c_str(),
                        c.trials, 100.0 * c.same_success / c.trials, c.lifted_a, c.lifted_b);
  if (c.verdicts > 0 && n > 0 && static_cast<std::size_t>(n) < sizeof buf) {
    std::snprintf(buf + n, sizeof buf - static_cast<std::size_t>(n), "; %d verdicts, same verdict %5.1f %%, lifted %d / %d",
                  c.verdicts, 100.0 * c.same_verdict / c.verdicts, c.verdict_lifted_a, c.verdict_lifted_b);
  }
  return std::string(buf) + "\n";
}

/// The robust verdicts' agreement: the headline figure when both runs judged robustly.
std::string verdict_head(const Agreement& agreement) {
  const Interval& v = agreement.same_verdict;
  char head[320];
  std::snprintf(head, sizeof head,
                "%d candidates with a verdict in both runs: same robust verdict (p_success >= %.2f) %.1f %% [%.1f, "
                "%.1f], lifted %d in A, %d in B, mean |p_success A - B| %.3f\n",
                agreement.all.verdicts, kVerdictThreshold, 100 * v.value, 100 * v.lo, 100 * v.hi,
                agreement.all.verdict_lifted_a, agreement.all.verdict_lifted_b,
                agreement.mean_abs_p_success_difference);
  return head;
}

}  // namespace

void run_compare(const CompareRequest& request, std::ostream& log) {
  const fs::path file_a = results_file(request.a), file_b = results_file(request.b);
  const ResultRows a = read_results({file_a}), b = read_results({file_b});
  Agreement agreement;
  try {
    agreement = compare_runs(a, b);
  } catch (const InputError& e) {
    throw InputError(file_b, 0, e.key(), e.message() + ": " + file_a.string() + " and " + file_b.string());
  }
  if (!request.out.empty()) {
    const fs::path dir = request.out.parent_path();
    if (!dir.empty()) fs::create_directories(dir);
    nlohmann::json report = agreement_to_json(agreement);
    report["a"] = file_a.string();
    report["b"] = file_b.string();
    write_json(request.out, report);
  }
  const Interval& s = agreement.same_success;
  char head[256];
  std::snprintf(head, sizeof head,
                "%d trials in both runs: same success %.1f %% [%.1f, %.1f], lifted %d in A, %d in B, mean "
                "|score A - B| %.3f\n",
                agreement.all.trials, 100 * s.value, 100 * s.lo, 100 * s.hi, agreement.all.lifted_a,
                agreement.all.lifted_b, agreement.mean_abs_score_difference);
  log << "A: " << file_a.string() << "\nB: " << file_b.string() << "\n";
  if (agreement.all.verdicts > 0) log << verdict_head(agreement);
  log << head;
  if (agreement.only_a + agreement.only_b + agreement.mismatched > 0) {
    log << "not compared: " << agreement.only_a << " executed in A only, " << agreement.only_b
        << " in B only, " << agreement.mismatched << " planned differently\n";
  }
  if (agreement.chosen.trials > 0) log << line("chosen grasps (rank 1)", agreement.chosen);
  log << "by gripper:\n";
  for (const auto& [name, c] : agreement.by_gripper) log << line(name, c);
  log << "by object kind:\n";
  for (const auto& [name, c] : agreement.by_object_kind) log << line(name, c);
  log << "outcomes that differ (A -> B):\n";
  for (const auto& [in_a, row] : agreement.outcomes) {
    for (const auto& [in_b, n] : row) {
      if (in_a != in_b) log << "  " << in_a << " -> " << in_b << ": " << n << "\n";
    }
  }
  if (!request.out.empty()) log << "wrote " << request.out.string() << "\n";
}

void add_compare_command(CLI::App& app, std::function<void()>& run_command) {
  auto request = std::make_shared<CompareRequest>();
  CLI::App* sub = app.add_subcommand(
      "compare",
      "Trial-by-trial agreement of two runs of one experiment, e.g. under two lift protocols: of the robust "
      "verdicts when both runs have them, and of the single trials (docs/experiments.md, Comparing two runs)");
  sub->add_option("a", request->a, "Run A: results.jsonl of `graspcell experiment`, or its directory")->required();
  sub->add_option("b", request->b, "Run B: the same experiment run otherwise")->required();
  sub->add_option("--out", request->out, "Agreement JSON to write");
  sub->callback([request, &run_command] { run_command = [request] { run_compare(*request, std::cout); }; });
}

}  // namespace graspcell
