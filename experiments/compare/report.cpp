// The outputs of `usvbench compare` in DIR: compare.json (gains, objectives,
// held-out paired differences, claim verdicts), figures/convergence.png and
// figures/tracking.png (analysis/plot_compare.py) and report.md/html with the
// tuned gains next to the printed/default ones.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "analysis/report.hpp"
#include "core/interrupt.hpp"
#include "experiments/io/figures.hpp"
#include "experiments/compare/internal.hpp"
#include "experiments/io/output_dir.hpp"

namespace usv {
namespace compare_detail {

namespace fs = std::filesystem;

namespace {

std::string opt_fmt(const std::optional<double>& v) { return v ? fmt(*v) : "—"; }
json opt_json(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }
double num(const json& j) { return j.is_number() ? j.get<double>() : std::nan(""); }

json compare_json(const CompareSpec& s, const Outputs& o) {
  json j = json::object();
  json cs = json::array();
  for (std::size_t c = 0; c < s.controllers.size(); ++c) {
    const auto& r = o.results[c];
    const TuneSpec& t = s.controllers[c].tune;
    json gains = json::array();
    for (std::size_t k = 0; k < r.keys.size(); ++k) {
      json g = {{"key", r.keys[k]}, {"printed", r.tune.start[k]}, {"tuned", r.tune.best[k]}};
      if (k < t.params.size()) {
        g["low"] = t.params[k].low;
        g["high"] = t.params[k].high;
        g["scale"] = t.params[k].log ? "log" : "linear";
      }
      gains.push_back(g);
    }
    cs.push_back({{"name", r.name},
                  {"type", s.controllers[c].type},
                  {"evaluations", r.tune.evaluations},
                  {"budget", t.optimizer.budget},
                  {"gains", gains},
                  {"objective",
                   {{"train", {{"printed", r.tune.train_start}, {"tuned", r.tune.train_best}}},
                    {"test", {{"printed", opt_json(r.tune.test_start)}, {"tuned", opt_json(r.tune.test_best)}}}}},
                  {"directory", r.name}});
  }
  j["controllers"] = cs;
  json nz = json::array();
  const TuneSpec& t0 = s.controllers[0].tune;
  for (std::size_t i = 0; i < t0.terms.size(); ++i)
    nz.push_back({{"metric", metric_name(t0.terms[i].metric)}, {"weight", t0.terms[i].weight},
                  {"normaliser", o.normalisers[i]}});
  j["objective_normalisers"] = nz;
  j["train_draws"] = t0.train.size();
  j["test"] = {{"draws", s.test_draws}, {"seed", s.test_seed}, {"directory", "heldout"}};
  j["heldout_paired"] = {{"reference", s.controllers[0].name},
                         {"comparisons", o.paired.value("comparisons", json::object())}};
  json cl = json::array();
  for (std::size_t i = 0; i < o.claims_tuned.size(); ++i) {
    const auto& a = o.claims_printed[i];
    const auto& b = o.claims_tuned[i];
    cl.push_back({{"id", b.id}, {"claim", b.claim}, {"verdict_printed", a.verdict}, {"verdict_tuned", b.verdict},
                  {"changed", a.verdict != b.verdict}, {"numbers_printed", a.numbers}, {"numbers_tuned", b.numbers}});
  }
  j["claims"] = cl;
  j["wall_seconds"] = o.wall_seconds;
  return j;
}

}  // namespace

void write_outputs(const CompareSpec& s, const CompareOptions& opt, const Outputs& o) {
  write_file_atomic(opt.out + "/compare.json", compare_json(s, o).dump(2) + "\n");
  const FigureDraw drawn = opt.figures ? draw_figures(ResultKind::compare, opt.out) : FigureDraw{};
  const std::vector<std::string>& figs = drawn.files;
  const TuneSpec& t0 = s.controllers[0].tune;

  Report rep("usvbench compare: every controller with its own tuned gains");
  std::string terms;
  for (std::size_t i = 0; i < t0.terms.size(); ++i)
    terms += std::string(i ? " + " : "") + fmt(t0.terms[i].weight) + " " + metric_name(t0.terms[i].metric) + " / " +
             fmt(o.normalisers[i]);
  rep.paragraph("Every controller tuned its sliding-mode gains with the same objective (per draw " + terms +
                ", the normalisers fixed by " + s.controllers[0].name +
                " at its start gains and shared), the same " + std::to_string(t0.train.size()) +
                " training draws and the same budget of " + std::to_string(t0.optimizer.budget) +
                " evaluations (`" + t0.optimizer.algorithm + "`" +
                (t0.optimizer.polish.empty() ? "" : ", polish `" + t0.optimizer.polish + "`") +
                "); every controller shares the scenario's virtual law (k1, k2, D). Then every tuned controller ran "
                "on the same " + std::to_string(s.test_draws) + " held-out draws (seed " +
                std::to_string(s.test_seed) + ", `heldout/`). Wall time " + fmt(o.wall_seconds) + " s.");
  rep.heading("Gains: printed/default against tuned");
  std::vector<std::vector<std::string>> rows;
  for (std::size_t c = 0; c < o.results.size(); ++c) {
    const auto& r = o.results[c];
    const TuneSpec& t = s.controllers[c].tune;
    for (std::size_t k = 0; k < r.keys.size(); ++k) {
      const std::string bounds = k < t.params.size() ? "[" + fmt(t.params[k].low) + ", " + fmt(t.params[k].high) + "]"
                                                     : "choice";
      rows.push_back({r.name, "`" + r.keys[k] + "`", bounds, format_number(r.tune.start[k]), format_number(r.tune.best[k])});
    }
  }
  rep.table({"controller", "key", "bounds", "printed/default", "tuned"}, rows);
  rep.heading("Objective (lower is better)");
  rows.clear();
  for (const auto& r : o.results)
    rows.push_back({r.name, std::to_string(r.tune.evaluations), fmt(r.tune.train_start), fmt(r.tune.train_best),
                    opt_fmt(r.tune.test_start), opt_fmt(r.tune.test_best)});
  rep.table({"controller", "evaluations", "train, printed", "train, tuned", "test, printed", "test, tuned"}, rows);
  if (std::find(figs.begin(), figs.end(), "convergence.png") != figs.end())
    rep.image("figures/convergence.png", "best objective so far vs evaluation, every controller");
  rep.heading("Held-out draws: paired differences against " + s.controllers[0].name);
  rep.paragraph("Tuned gains, common random numbers (the same draws for every controller). Difference = controller "
                "minus reference over the pairs where both are finite, with its bootstrap interval; win rate counts "
                "every pair (never-settled and diverged runs rank worst); p after Holm's correction. Full tables: "
                "`heldout/paired.csv`, `heldout/summary.csv`, `heldout/report.md`.");
  rows.clear();
  const json comps = o.paired.value("comparisons", json::object());
  for (auto it = comps.begin(); it != comps.end(); ++it)
    for (auto m = it.value().begin(); m != it.value().end(); ++m) {
      const json& e = m.value();
      const json ci = e.value("difference_ci", json::array());
      rows.push_back({it.key(), m.key(), fmt(num(e["mean_difference"])),
                      "[" + fmt(ci.size() == 2 ? num(ci[0]) : std::nan("")) + ", " +
                          fmt(ci.size() == 2 ? num(ci[1]) : std::nan("")) + "]",
                      fmt(num(e["win_rate"]), 3),
                      std::to_string(e.value("wins", 0L)) + "/" + std::to_string(e.value("ties", 0L)) + "/" +
                          std::to_string(e.value("losses", 0L)),
                      fmt(num(e["wilcoxon_p_holm"]), 3)});
    }
  rep.table({"controller", "metric", "mean difference", "interval", "win rate", "wins/ties/losses", "p (Holm)"}, rows);
  if (!o.claims_tuned.empty()) {
    rep.heading("The paper's claims under printed/default and tuned gains");
    rep.paragraph("Both columns are evaluated the same way (analysis/claims.cpp) on paper_straight, paper_circle and "
                  "their actuator-limited versions; the tuned gains are those tuned above, applied on every scenario "
                  "(the other keys keep each scenario's values).");
    rows.clear();
    for (std::size_t i = 0; i < o.claims_tuned.size(); ++i) {
      const auto& a = o.claims_printed[i];
      const auto& b = o.claims_tuned[i];
      rows.push_back({b.id, b.claim, a.verdict, b.verdict + (a.verdict != b.verdict ? " (changed)" : ""), b.numbers});
    }
    rep.table({"id", "claim", "printed/default gains", "tuned gains", "numbers, tuned"}, rows);
  }
  if (std::find(figs.begin(), figs.end(), "tracking.png") != figs.end()) {
    rep.heading("Tracking");
    rep.image("figures/tracking.png", "x-y path and e_p(t) on the first training draw: tuned (solid) and printed/default "
                                      "(dashed) gains of every controller");
  }
  rep.figures_not_drawn(drawn.report_note(opt.out));
  write_file_atomic(opt.out + "/report.md", rep.markdown());
  write_file_atomic(opt.out + "/report.html", rep.html());
  throw_if_interrupted();  // Ctrl-C while drawing: the results and report are written, exit 130/143
}

}  // namespace compare_detail
}  // namespace usv
