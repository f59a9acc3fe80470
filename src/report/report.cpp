// report.html (docs/calibration.md, Report).
#include "report/report.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <numeric>
#include <set>

#include "core/errors.hpp"
#include "report/svg.hpp"

namespace graspcell {
namespace fs = std::filesystem;
using nlohmann::json;

std::string escape_html(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string base64(const std::string& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += table[(v >> 6) & 63];
    out += table[v & 63];
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8);
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += table[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

namespace {

void check_interval(const json& c, const std::string& key, const fs::path& file, const std::string& prefix = "") {
  const auto it = c.find(key);
  if (it == c.end() || !it->is_object()) throw InputError(file, 0, prefix + key, "missing or not an object");
  for (const char* f : {"value", "lo", "hi"}) {
    const auto v = it->find(f);
    if (v == it->end() || !(v->is_number() || v->is_null()))
      throw InputError(file, 0, prefix + key + "." + f, "missing, or not a number or null");
  }
}

void check_weights(const json& c, const std::string& key, const fs::path& file) {
  const auto it = c.find(key);
  if (it == c.end() || !it->is_object()) throw InputError(file, 0, key, "missing or not an object");
  for (const char* name : kCriterionNames) {
    const auto v = it->find(name);
    if (v == it->end() || !v->is_number()) throw InputError(file, 0, key + "." + name, "missing or not a number");
  }
}

const char* kFigureKeys[] = {"top1_hand", "top1_calibrated", "top1_random", "top1_oracle", "spearman_rho"};

}  // namespace

void check_calibration(const json& c, const fs::path& file) {
  if (!c.is_object()) throw InputError(file, 0, "", "not a calibration.json object");
  for (const char* k : kFigureKeys) check_interval(c, k, file);
  check_weights(c, "weights_hand", file);
  check_weights(c, "weights_calibrated", file);
  for (const char* group : {"by_object_kind", "by_gripper"}) {
    const auto it = c.find(group);
    if (it == c.end() || !it->is_object()) throw InputError(file, 0, group, "missing or not an object");
    for (const auto& [name, figures] : it->items()) {
      if (!figures.is_object()) throw InputError(file, 0, std::string(group) + "." + name, "not an object");
      for (const char* k : kFigureKeys) check_interval(figures, k, file, std::string(group) + "." + name + ".");
    }
  }
}

namespace {

double num_or_nan(const json& j) { return j.is_number() ? j.get<double>() : NAN; }

std::string pct(double v) { return std::isfinite(v) ? svg::fixed(100 * v, 1) + " %" : "&#8211;"; }

double mean(const std::vector<double>& v) {
  return v.empty() ? NAN : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

/// Lift trials behind an executed row: its verdict's perturbed trials when it
/// has one, else its single trial.
int trials_of(const TrialRow& r) { return r.verdict ? r.verdict->trials : 1; }
int successes_of(const TrialRow& r) { return r.verdict ? r.verdict->successes : r.lift->success ? 1 : 0; }

/// Wilson 95 % interval of a mean over `n` scenes of values in [0, 1], as
/// successes n × mean: exact for 1s and 0s, conservative for p_success values
/// (whose variance is at most mean × (1 - mean)).
std::pair<double, double> mean_interval(double mean, double n) { return wilson_interval(mean * n, n); }

/// The experiment's own choices (its row scores) for one subset of rows:
/// top-1, random and oracle as mean expected success over scenes.
struct GroupStats {
  std::string name;
  int scenes = 0, executed = 0;
  int trials = 0, trial_successes = 0;  ///< lift trials behind the executed rows (trials_of)
  double chosen = NAN, chosen_lo = NAN, chosen_hi = NAN, random = NAN, oracle = NAN, oracle_lo = NAN, oracle_hi = NAN;
};

GroupStats group_stats(const std::string& name, const std::vector<TrialRow>& rows, const std::vector<double>& scores,
                       const std::function<bool(const TrialRow&)>& keep) {
  GroupStats g;
  g.name = name;
  const Dataset d = make_dataset(rows, keep);
  g.scenes = static_cast<int>(d.groups.size());
  for (const TrialRow& r : rows) {
    if (!keep(r) || !r.lift) continue;
    ++g.executed;
    g.trials += trials_of(r);
    g.trial_successes += successes_of(r);
  }
  if (d.groups.empty()) return g;
  const double n = static_cast<double>(d.groups.size());
  g.chosen = mean(top1_per_group(d.groups, rows, scores));
  std::tie(g.chosen_lo, g.chosen_hi) = mean_interval(g.chosen, n);
  g.random = mean(random_per_group(d.groups, rows));
  g.oracle = mean(oracle_per_group(d.groups, rows));
  std::tie(g.oracle_lo, g.oracle_hi) = mean_interval(g.oracle, n);
  return g;
}

std::string success_section(const std::string& id, const std::string& heading, const std::vector<GroupStats>& groups) {
  std::string s = "<section id=\"" + id + "\"><h2>" + escape_html(heading) + "</h2>";
  if (groups.empty()) return s + "<p>No rows.</p></section>";
  std::vector<std::string> cats;
  svg::Series chosen{"chosen (experiment's rank 1)", "#2e6fd8", {}, {}, {}};
  svg::Series random{"random candidate", "#b0b7bf", {}, {}, {}};
  svg::Series oracle{"oracle", "#444c56", {}, {}, {}};
  for (const GroupStats& g : groups) {
    cats.push_back(g.name);
    chosen.value.push_back(g.chosen);
    chosen.lo.push_back(g.chosen_lo);
    chosen.hi.push_back(g.chosen_hi);
    random.value.push_back(g.random);
    random.lo.push_back(NAN);
    random.hi.push_back(NAN);
    oracle.value.push_back(g.oracle);
    oracle.lo.push_back(g.oracle_lo);
    oracle.hi.push_back(g.oracle_hi);
  }
  s += "<figure>" + svg::bar_chart(heading + ": top-1 lift success", cats, {chosen, random, oracle}, 1.0, true) +
       "<figcaption>Mean expected success over scenes of the chosen candidate (among the scene's executed, "
       "accepted candidates of that kind or gripper): its robust verdict's p_success, else 1 or 0 from its single "
       "trial; the oracle takes each scene's best. Whiskers: Wilson 95 % intervals of the mean over scenes "
       "(conservative for p_success values).</figcaption></figure>";
  s += "<table><thead><tr><th></th><th>scenes</th><th>chosen</th><th>random</th><th>oracle</th><th>executed "
       "candidates</th><th>lift trials</th><th>of which lifted</th></tr></thead><tbody>";
  for (const GroupStats& g : groups) {
    s += "<tr><th>" + escape_html(g.name) + "</th><td>" + std::to_string(g.scenes) + "</td><td>" + pct(g.chosen) +
         " [" + pct(g.chosen_lo) + ", " + pct(g.chosen_hi) + "]</td><td>" + pct(g.random) + "</td><td>" +
         pct(g.oracle) + "</td><td>" + std::to_string(g.executed) + "</td><td>" + std::to_string(g.trials) +
         "</td><td>" + pct(g.trials > 0 ? static_cast<double>(g.trial_successes) / g.trials : NAN) + "</td></tr>";
  }
  return s + "</tbody></table></section>";
}

svg::Series figure_series(const std::string& name, const std::string& colour, const std::vector<const json*>& rows,
                          const std::string& key) {
  svg::Series s{name, colour, {}, {}, {}};
  for (const json* r : rows) {
    const json& f = (*r)[key];
    s.value.push_back(num_or_nan(f["value"]));
    s.lo.push_back(num_or_nan(f["lo"]));
    s.hi.push_back(num_or_nan(f["hi"]));
  }
  return s;
}

std::string interval_text(const json& f, bool percent) {
  const double v = num_or_nan(f["value"]), lo = num_or_nan(f["lo"]), hi = num_or_nan(f["hi"]);
  if (percent) return pct(v) + " [" + pct(lo) + ", " + pct(hi) + "]";
  return svg::fixed(v, 3) + " [" + svg::fixed(lo, 3) + ", " + svg::fixed(hi, 3) + "]";
}

std::string calibration_section(const std::optional<json>& cal) {
  std::string s = "<section id=\"calibration\"><h2>Calibration: hand vs calibrated weights</h2>";
  if (!cal) {
    return s + "<p class=\"note\">No calibration.json in this folder: run <code>graspcell calibrate "
               "DIR/results.jsonl --out DIR/weights.yaml</code>, then the report again.</p></section>";
  }
  const json& c = *cal;
  std::vector<std::string> cats = {"all scenes"};
  std::vector<const json*> rows = {&c};
  for (const char* group : {"by_object_kind", "by_gripper"}) {
    for (const auto& [name, f] : c[group].items()) {
      cats.push_back(name);
      rows.push_back(&f);
    }
  }
  const std::vector<svg::Series> series = {figure_series("hand weights", "#8a6d3b", rows, "top1_hand"),
                                           figure_series("calibrated (held out)", "#2e6fd8", rows, "top1_calibrated"),
                                           figure_series("random", "#b0b7bf", rows, "top1_random"),
                                           figure_series("oracle", "#444c56", rows, "top1_oracle")};
  s += "<figure>" + svg::bar_chart("Top-1 lift success before and after calibration", cats, series, 1.0, true) +
       "<figcaption>All scenes, then per object kind, then per gripper. Calibrated: each scene ranked by the weights "
       "fitted without its fold (" +
       std::to_string(c.value("folds", 0)) + "-fold, by scene). Whiskers: bootstrap 95 % intervals over scenes (" +
       std::to_string(c.value("bootstrap", 0)) + " resamples).</figcaption></figure>";
  s += "<table><thead><tr><th></th><th>scenes</th><th>hand</th><th>calibrated (held out)</th><th>random</th>"
       "<th>oracle</th><th>&#961; hand</th><th>&#961; calibrated</th></tr></thead><tbody>";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const json& f = *rows[i];
    s += "<tr><th>" + escape_html(cats[i]) + "</th><td>" + std::to_string(f.value("scenes", 0)) + "</td><td>" +
         interval_text(f["top1_hand"], true) + "</td><td>" + interval_text(f["top1_calibrated"], true) + "</td><td>" +
         interval_text(f["top1_random"], true) + "</td><td>" + interval_text(f["top1_oracle"], true) + "</td><td>" +
         interval_text(f["spearman_rho"], false) + "</td><td>" +
         (f.contains("spearman_rho_calibrated") ? interval_text(f["spearman_rho_calibrated"], false) : "&#8211;") +
         "</td></tr>";
  }
  s += "</tbody></table>";
  if (c.contains("target") && c["target"].is_string()) {
    s += "<p>Target: " + escape_html(c["target"].get<std::string>()) + " (" +
         std::to_string(c.value("verdict_rows", 0)) + " of " + std::to_string(c.value("executed_rows", 0)) +
         " executed rows with a robust verdict; docs/calibration.md).</p>";
  }
  if (c.contains("goal") && c["goal"].is_object()) {
    const bool met = c["goal"].value("met", false);
    s += std::string("<p class=\"") + (met ? "ok" : "warn") + "\">Goal (calibrated &#8805; hand + 5 points, or &#8805; " +
         "97 % of the oracle, held out): " + (met ? "met" : "not met") + ".</p>";
  }
  return s + "</section>";
}

/// The fitted ranker (calibration.json's `ranker`): each success model's
/// held-out top-1, gain and Brier score, and its reliability diagram.
std::string reliability_section(const std::optional<json>& cal) {
  std::string s = "<section id=\"reliability\"><h2>Fitted ranker: success models</h2>";
  if (!cal || !cal->contains("ranker") || !(*cal)["ranker"].is_object())
    return s + "<p class=\"note\">No fitted ranker in calibration.json (graspcell calibrate fits one by "
               "default; docs/calibration.md, Fitted ranker).</p></section>";
  const json& r = (*cal)["ranker"];
  const char* colours[] = {"#2e6fd8", "#d8782e", "#2a9d58"};
  std::vector<svg::Calibration> lines;
  std::string table = "<table><thead><tr><th>model</th><th>top-1 (held out)</th><th>gain over hand</th>"
                      "<th>&#961; within scene</th><th>Brier score</th></tr></thead><tbody>";
  for (const auto& [name, m] : r["models"].items()) {
    svg::Calibration line{name, colours[lines.size() % 3], {}, {}, {}};
    for (const json& bin : m["reliability"]) {
      line.rows.push_back(bin.value("rows", 0));
      line.predicted.push_back(num_or_nan(bin["predicted"]));
      line.observed.push_back(num_or_nan(bin["observed"]));
    }
    lines.push_back(line);
    table += "<tr><th>" + escape_html(name) + "</th><td>" + interval_text(m["top1"], true) + "</td><td>" +
             interval_text(m["gain"], true) + "</td><td>" +
             (m.contains("spearman_rho_within_scene") ? interval_text(m["spearman_rho_within_scene"], false) : "&#8211;") +
             "</td><td>" + svg::fixed(num_or_nan(m["brier"]), 4) + "</td></tr>";
  }
  table += "<tr><th>per-fold choice</th><td>" + interval_text(r["top1_chosen"], true) + "</td><td>" +
           interval_text(r["gain_chosen"], true) + "</td><td>" +
           interval_text(r["spearman_rho_chosen_within_scene"], false) + "</td><td>&#8211;</td></tr></tbody></table>";
  s += "<figure>" + svg::reliability_diagram("Observed vs predicted success, held out", lines) +
       "<figcaption>Every choosable row predicted by the model fitted without its scene's fold, in ten bins of "
       "predicted success; the dashed diagonal is a perfectly calibrated model. Marker area: rows in the bin."
       "</figcaption></figure>" + table;
  std::string folds;
  for (const json& c : r["fold_choice"]) folds += (folds.empty() ? "" : ", ") + escape_html(c.get<std::string>());
  s += "<p>Per outer fold the inner cross-validation chose: " + folds + ". On all scenes it chooses " +
       escape_html(r.value("choice", std::string("?"))) + "; the model written by --ranker-out is " +
       (r["model"].is_string() ? escape_html(r["model"].get<std::string>()) : std::string("none")) + ".</p>";
  return s + "</section>";
}

std::string weights_section(const std::optional<json>& cal) {
  std::string s = "<section id=\"weights\"><h2>Criterion weights</h2>";
  if (!cal) return s + "<p class=\"note\">No calibration.json: no weights to compare.</p></section>";
  std::vector<std::string> cats;
  svg::Series hand{"hand", "#8a6d3b", {}, {}, {}}, fitted{"calibrated", "#2e6fd8", {}, {}, {}};
  double sh = 0, sc = 0;
  for (const char* n : kCriterionNames) {
    sh += (*cal)["weights_hand"][n].get<double>();
    sc += (*cal)["weights_calibrated"][n].get<double>();
  }
  for (const char* n : kCriterionNames) {
    cats.push_back(n);
    hand.value.push_back(sh > 0 ? (*cal)["weights_hand"][n].get<double>() / sh : NAN);
    fitted.value.push_back(sc > 0 ? (*cal)["weights_calibrated"][n].get<double>() / sc : NAN);
  }
  s += "<figure>" + svg::bar_chart("Share of the weight sum per criterion", cats, {hand, fitted}, 1.0, true) +
       "<figcaption>The score is &#931; w&#7522; s&#7522; / &#931; w&#7522;, so only the shares matter.</figcaption>"
       "</figure>";
  s += "<table><thead><tr><th>criterion</th><th>hand</th><th>calibrated</th></tr></thead><tbody>";
  for (const char* n : kCriterionNames) {
    s += std::string("<tr><th>") + n + "</th><td>" + svg::fixed((*cal)["weights_hand"][n].get<double>(), 3) +
         "</td><td>" + svg::fixed((*cal)["weights_calibrated"][n].get<double>(), 3) + "</td></tr>";
  }
  return s + "</tbody></table></section>";
}

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return {};
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::string image_mime(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".png") return "image/png";
  if (ext == ".jpg" || ext == ".jpeg") return "image/jpeg";
  return {};
}

/// The overlay image of the row's scene as an <img>, or "" when it has none that can be read.
std::string overlay_image(const ResultRows& rows, const TrialRow& t) {
  const auto sc = rows.scenes.find(t.scene);
  if (sc == rows.scenes.end() || !sc->second.overlay || image_mime(*sc->second.overlay).empty()) return {};
  const std::string bytes = read_bytes(*sc->second.overlay);
  if (bytes.empty()) return {};
  return "<img alt=\"overlay of " + escape_html(t.scene) + "\" src=\"data:" + image_mime(*sc->second.overlay) +
         ";base64," + base64(bytes) + "\">";
}

/// Failure names and trial counts, "name n, name n" ("" when none).
std::string failure_counts(const std::map<std::string, int>& failures) {
  std::string s;
  for (const auto& [reason, n] : failures) s += (s.empty() ? "" : ", ") + escape_html(reason) + " " + std::to_string(n);
  return s;
}

/// The outcome line and the facts of one chosen candidate: its robust verdict when it has one, its single trial.
std::string card_facts(const TrialRow& t) {
  const LiftRecord& l = *t.lift;
  const std::string single = l.success ? "lifted" : "failed: " + escape_html(l.failure ? name(*l.failure) : "unknown");
  std::string s;
  if (t.verdict) {
    const VerdictRecord& v = *t.verdict;
    s += "<p class=\"outcome\">p_success " + svg::fixed(v.p_success, 2) + " [" + svg::fixed(v.lo, 2) + ", " +
         svg::fixed(v.hi, 2) + "]: lifted in " + std::to_string(v.successes) + " of " + std::to_string(v.trials) +
         " perturbed trials</p><dl>";
    if (!v.failures.empty()) s += "<dt>failures</dt><dd>" + failure_counts(v.failures) + "</dd>";
    s += "<dt>single trial</dt><dd>" + single + "</dd>";
  } else {
    s += "<p class=\"outcome\">" + single + "</p><dl>";
  }
  return s + "<dt>object</dt><dd>" + escape_html(t.object_kind) + (t.bagged ? " (bagged)" : "") +
         (t.pile ? ", pile" : "") + "</dd><dt>gripper</dt><dd>" + escape_html(t.gripper) + "</dd><dt>candidate</dt><dd>" +
         std::to_string(t.candidate) + " " + escape_html(t.candidate_kind) + "</dd><dt>rank score</dt><dd>" +
         svg::fixed(t.score, 3) + "</dd><dt>lift score</dt><dd>" + svg::fixed(l.score, 3) + "</dd><dt>slip, tilt</dt><dd>" +
         svg::fixed(l.slip_mm, 1) + " mm, " + svg::fixed(l.tilt_deg, 1) + "&#176;</dd></dl>";
}

std::string gallery_section(const ResultRows& rows, const Dataset& data, const std::vector<double>& scores,
                            const ReportOptions& options) {
  std::string s = "<section id=\"gallery\"><h2>Gallery: the chosen grasp of each scene, failures first</h2>";
  struct Item {
    int row;
    double expected;  ///< expected_success of the row
    const std::string* scene;
  };
  std::vector<Item> items;
  for (const Group& g : data.groups) {
    const int r = choose(g, scores);
    items.push_back({r, expected_success(rows.trials[static_cast<std::size_t>(r)]),
                     &data.scenes[static_cast<std::size_t>(g.scene)]});
  }
  // Least likely to lift first; without verdicts, failures (0) before successes (1).
  std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) { return a.expected < b.expected; });
  const std::size_t shown = std::min(items.size(), static_cast<std::size_t>(std::max(options.gallery, 0)));
  const long failures = std::count_if(items.begin(), items.end(), [](const Item& i) { return i.expected < kVerdictThreshold; });
  const bool judged = std::any_of(items.begin(), items.end(),
                                  [&](const Item& i) { return rows.trials[static_cast<std::size_t>(i.row)].verdict; });
  s += "<p>" + std::to_string(failures) + " of " + std::to_string(items.size()) + " chosen grasps failed" +
       (judged ? " (a robust verdict fails below p_success " + svg::fixed(kVerdictThreshold, 2) + ")" : "") +
       "; showing " + std::to_string(shown) + ".</p><div class=\"cards\">";
  std::vector<std::string> names(kCriterionNames.begin(), kCriterionNames.end());
  for (std::size_t i = 0; i < shown; ++i) {
    const TrialRow& t = rows.trials[static_cast<std::size_t>(items[i].row)];
    s += std::string("<div class=\"card ") + (items[i].expected >= kVerdictThreshold ? "success" : "failure") + "\">";
    s += "<h3>" + escape_html(*items[i].scene) + "</h3>";
    const std::string image = overlay_image(rows, t);
    s += image.empty() ? svg::mini_bars(names, std::vector<double>(t.criteria.begin(), t.criteria.end())) : image;
    s += card_facts(t) + "</div>";
  }
  return s + "</div></section>";
}

const char* kStyle = R"(
body{font-family:system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;margin:0 auto;max-width:1100px;padding:1em 2em;color:#1f2328;background:#fff}
h1{font-size:1.6em;margin-bottom:.2em}h2{border-bottom:1px solid #d0d7de;padding-bottom:.2em;margin-top:1.6em}
nav a{margin-right:1em}table{border-collapse:collapse;margin:.6em 0;font-size:.9em}
th,td{border:1px solid #d0d7de;padding:.25em .6em;text-align:right}thead th{background:#f6f8fa}tbody th{text-align:left}
figure{margin:.6em 0}figcaption{font-size:.85em;color:#57606a;max-width:800px}svg{max-width:100%;height:auto}
.grid{stroke:#eaeef2}.axis{stroke:#57606a}.frame{fill:none;stroke:#d0d7de}.whisker{stroke:#1f2328;stroke-width:1.2;fill:none}
.tick{font-size:10px;fill:#57606a}.label{font-size:11px;fill:#1f2328}.chart-title{font-size:13px;font-weight:600;fill:#1f2328}
.pt-good circle,.pt-good-l{fill:#2a9d58;fill-opacity:.6}.pt-bad circle,.pt-bad-l{fill:#c0392b;fill-opacity:.6}
.track{fill:#eaeef2}.fill{fill:#2e6fd8}.note{color:#57606a}.ok{color:#2a9d58;font-weight:600}.warn{color:#c0392b;font-weight:600}
.cards{display:grid;grid-template-columns:repeat(auto-fill,minmax(290px,1fr));gap:12px}
.card{border:1px solid #d0d7de;border-left:6px solid;border-radius:6px;padding:.5em .8em;font-size:.85em}
.card.success{border-left-color:#2a9d58}.card.failure{border-left-color:#c0392b}.card h3{margin:.2em 0;font-size:1em;word-break:break-all}
.card img{width:100%;height:auto}.outcome{font-weight:600}.card.failure .outcome{color:#c0392b}.card.success .outcome{color:#2a9d58}
dl{display:grid;grid-template-columns:auto 1fr;gap:0 .8em;margin:.3em 0}dt{color:#57606a}dd{margin:0}
)";

/// The document's head and the title with its table of contents.
std::string html_head(const ReportOptions& options) {
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><meta name=\"viewport\" "
                  "content=\"width=device-width,initial-scale=1\"><title>" +
                  escape_html(options.title) + "</title><style>" + kStyle + "</style></head><body>\n";
  h += "<h1>" + escape_html(options.title) + "</h1><nav>";
  for (const char* id : kReportSections) h += std::string("<a href=\"#") + id + "\">" + id + "</a>";
  h += "</nav>\n";
  return h;
}

/// Counts, the experiment's top-1 success and, with a calibration, its held-out figures.
std::string summary_section(const std::vector<TrialRow>& trials, const std::vector<double>& scores,
                            const Dataset& data, const std::optional<json>& calibration) {
  std::set<std::string> scenes;
  int executed = 0, lifted = 0, judged = 0, verdict_trials = 0, verdict_successes = 0;
  int refined = 0, unstable = 0;  // nominal and perturbed trials
  for (const TrialRow& t : trials) {
    scenes.insert(t.scene);
    if (!t.lift) continue;
    ++executed;
    lifted += t.lift->success ? 1 : 0;
    refined += t.lift->refinements > 0 ? 1 : 0;
    unstable += t.lift->failure == LiftFailure::UnstableSimulation ? 1 : 0;
    if (!t.verdict) continue;
    ++judged;
    verdict_trials += t.verdict->trials;
    verdict_successes += t.verdict->successes;
    refined += t.verdict->refined;
    unstable += static_cast<int>(t.verdict->unstable.size());
  }
  const GroupStats all = group_stats("all", trials, scores, [](const TrialRow&) { return true; });
  std::string h = "<section id=\"summary\"><h2>Summary</h2><table><tbody>";
  h += "<tr><th>scenes</th><td>" + std::to_string(scenes.size()) + "</td></tr>";
  h += "<tr><th>scenes with a choosable (executed, accepted) candidate</th><td>" + std::to_string(data.groups.size()) +
       "</td></tr>";
  h += "<tr><th>candidate rows</th><td>" + std::to_string(trials.size()) + "</td></tr>";
  h += "<tr><th>executed lift trials</th><td>" + std::to_string(executed) + " (" +
       pct(executed > 0 ? static_cast<double>(lifted) / executed : NAN) + " lifted)</td></tr>";
  if (judged > 0) {
    h += "<tr><th>candidates with a robust verdict</th><td>" + std::to_string(judged) + ": " +
         std::to_string(verdict_trials) + " perturbed trials (" +
         pct(static_cast<double>(verdict_successes) / verdict_trials) + " lifted)</td></tr>";
  }
  h += "<tr><th>trials refined at finer steps after an unstable run / still unstable</th><td>" +
       std::to_string(refined) + " / " + std::to_string(unstable) + "</td></tr>";
  h += std::string("<tr><th>top-1 success of the experiment's ranking") + (judged > 0 ? " (mean p_success)" : "") +
       "</th><td>" + pct(all.chosen) + " [" + pct(all.chosen_lo) + ", " + pct(all.chosen_hi) + "]</td></tr>";
  h += "<tr><th>random candidate / oracle</th><td>" + pct(all.random) + " / " + pct(all.oracle) + "</td></tr>";
  if (calibration) {
    h += "<tr><th>top-1 hand &#8594; calibrated (held out)</th><td>" +
         interval_text((*calibration)["top1_hand"], true) + " &#8594; " +
         interval_text((*calibration)["top1_calibrated"], true) + "</td></tr>";
    h += std::string("<tr><th>Spearman &#961;, rank score vs ") + (judged > 0 ? "p_success" : "lift score") +
         " (hand weights)</th><td>" +
         interval_text((*calibration)["spearman_rho"], false) + "</td></tr>";
  }
  h += "</tbody></table></section>\n";
  return h;
}

/// The success tables by object kind and by gripper, each followed by a newline.
std::string success_sections(const std::vector<TrialRow>& trials, const std::vector<double>& scores) {
  std::set<std::string> kinds, grippers;
  for (const TrialRow& t : trials) {
    kinds.insert(t.object_kind);
    grippers.insert(t.gripper);
  }
  std::vector<GroupStats> by_kind, by_gripper;
  for (const std::string& k : kinds)
    by_kind.push_back(group_stats(k, trials, scores, [&](const TrialRow& t) { return t.object_kind == k; }));
  for (const std::string& g : grippers)
    by_gripper.push_back(group_stats(g, trials, scores, [&](const TrialRow& t) { return t.gripper == g; }));
  return success_section("success-by-object-kind", "Success by object kind", by_kind) + "\n" +
         success_section("success-by-gripper", "Success by gripper", by_gripper) + "\n";
}

/// Lift trials by outcome over a set of executed rows (trials_of each).
struct FailureCounts {
  int trials = 0, lifted = 0;
  std::map<std::string, int> by_reason;  ///< failure name ("unknown" when a failed trial has none) -> trials
  void add(const TrialRow& r) {
    trials += trials_of(r);
    lifted += successes_of(r);
    if (r.verdict) {
      for (const auto& [reason, n] : r.verdict->failures) by_reason[reason] += n;
    } else if (!r.lift->success) {
      ++by_reason[r.lift->failure ? name(*r.lift->failure) : "unknown"];
    }
  }
};

/// Why lift trials failed: over every executed candidate, and over each scene's chosen one.
std::string failures_section(const std::vector<TrialRow>& trials, const std::vector<double>& scores, const Dataset& data) {
  FailureCounts all, chosen;
  for (const TrialRow& t : trials) {
    if (t.lift) all.add(t);
  }
  for (const Group& g : data.groups) chosen.add(trials[static_cast<std::size_t>(choose(g, scores))]);
  std::set<std::string> reasons;
  for (const auto& [reason, n] : all.by_reason) reasons.insert(reason);
  std::string s = "<section id=\"failures\"><h2>Why lift trials failed</h2><table><thead><tr><th></th><th>all "
                  "executed candidates</th><th>chosen candidates</th></tr></thead><tbody>";
  const auto cells = [](int n, int of) {
    return "<td>" + std::to_string(n) + " (" + pct(of > 0 ? static_cast<double>(n) / of : NAN) + ")</td>";
  };
  s += "<tr><th>lift trials</th><td>" + std::to_string(all.trials) + "</td><td>" + std::to_string(chosen.trials) +
       "</td></tr><tr><th>lifted</th>" + cells(all.lifted, all.trials) + cells(chosen.lifted, chosen.trials) + "</tr>";
  for (const std::string& reason : reasons) {
    const auto it = chosen.by_reason.find(reason);
    s += "<tr><th>" + escape_html(reason) + "</th>" + cells(all.by_reason[reason], all.trials) +
         cells(it == chosen.by_reason.end() ? 0 : it->second, chosen.trials) + "</tr>";
  }
  return s + "</tbody></table><p class=\"note\">A candidate with a robust verdict counts its perturbed trials and "
             "their failures; one without counts its single trial.</p></section>\n";
}

/// Rank score vs lift score of every executed, accepted candidate (at most about scatter_points drawn).
std::string rank_vs_lift_section(const std::vector<TrialRow>& trials, const Dataset& data,
                                 const ReportOptions& options) {
  std::vector<double> xs, ys;
  std::vector<svg::Point> points;
  bool judged = false;
  std::vector<int> members;
  for (const Group& g : data.groups) members.insert(members.end(), g.rows.begin(), g.rows.end());
  std::sort(members.begin(), members.end());
  const std::size_t stride =
      std::max<std::size_t>(1, (members.size() + static_cast<std::size_t>(std::max(options.scatter_points, 1)) - 1) /
                                   static_cast<std::size_t>(std::max(options.scatter_points, 1)));
  for (std::size_t i = 0; i < members.size(); ++i) {
    const TrialRow& t = trials[static_cast<std::size_t>(members[i])];
    judged = judged || t.verdict.has_value();
    xs.push_back(t.score);
    ys.push_back(lift_measure(t));
    if (i % stride == 0) points.push_back({t.score, lift_measure(t), expected_success(t) >= kVerdictThreshold});
  }
  const std::string y = judged ? "p_success (else lift score)" : "lift score";
  return "<section id=\"rank-vs-lift\"><h2>Rank score vs lift score</h2><figure>" +
         svg::scatter("Rank score (experiment's weights) vs " + std::string(judged ? "robust p_success" : "lift stability score"),
                      "rank score", y, points, "lifted", "failed") +
         "<figcaption>Every executed, accepted candidate" +
         (stride > 1 ? " (every " + std::to_string(stride) + "th of " + std::to_string(members.size()) + ")" : "") +
         ". Spearman &#961; (pooled over rows): " + svg::fixed(spearman(xs, ys), 3) +
         (judged ? " against p_success where the candidate has a robust verdict (lifted: p_success &#8805; " +
                       svg::fixed(kVerdictThreshold, 2) + "), else its lift score" : "") +
         ". The paper's reality check: a good ranking puts stable grasps on the right.</figcaption></figure></section>\n";
}

}  // namespace

std::string report_html(const ResultRows& rows, const std::optional<json>& calibration, const ReportOptions& options) {
  const std::vector<TrialRow>& trials = rows.trials;
  std::vector<double> scores(trials.size());
  for (std::size_t i = 0; i < trials.size(); ++i) scores[i] = trials[i].score;
  const Dataset data = make_dataset(trials);

  std::string h = html_head(options);
  h += summary_section(trials, scores, data, calibration);
  h += success_sections(trials, scores);
  h += failures_section(trials, scores, data);
  h += calibration_section(calibration) + "\n";
  h += reliability_section(calibration) + "\n";
  h += rank_vs_lift_section(trials, data, options);
  h += weights_section(calibration) + "\n";
  h += gallery_section(rows, data, scores, options) + "\n";
  h += "</body></html>\n";
  return h;
}

}  // namespace graspcell
