// The outputs of `usvbench tune` in DIR (docs/tuning.md "Outputs in DIR"):
// best.json, history.csv, tracks/, figures/, the report and summary.json (last),
// written by the writer process only, under temporary names renamed into place.
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "analysis/report.hpp"
#include "core/interrupt.hpp"
#include "experiments/io/figures.hpp"
#include "experiments/io/output_dir.hpp"
#include "experiments/run/run.hpp"
#include "experiments/sim/scenario.hpp"
#include "experiments/exec/task_distributor.hpp"
#include "experiments/tune/internal.hpp"

namespace usv {
namespace tune_detail {

namespace fs = std::filesystem;

namespace {

std::string join_values(const std::vector<std::string>& keys, const std::vector<double>& x) {
  std::string s;
  for (std::size_t i = 0; i < keys.size(); ++i) s += (i ? ", " : "") + keys[i] + " = " + format_number(x[i]);
  return s;
}

void write_report(const TuneSpec& s, const TuneOptions& opt, const TuneRun& run, const TuneResult& res,
                  const json& summary, const FigureDraw& figures) {
  const OptimizerSettings& o = s.optimizer;
  const auto keys = tuned_keys(s);
  const Row& best = run.rows[static_cast<std::size_t>(run.best_index)];
  const auto& norms = run.norms;
  Report rep("usvbench tune");
  rep.paragraph(std::string(res.complete ? "Complete" : "Stopped early (finish with `--resume`)") + ": " +
                std::to_string(res.evaluations) + " evaluations (budget " + std::to_string(o.budget) +
                " + the start), " + std::to_string(run.replayed) + " replayed from the journal, " +
                fmt(res.wall_seconds) + " s wall. Algorithm `" + o.algorithm + "`" +
                (o.polish.empty() ? "" : ", polish `" + o.polish + "`") + ", seed " + std::to_string(o.seed) +
                ". Best at evaluation " + std::to_string(run.best_index) + ".");
  std::vector<std::vector<std::string>> prow;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    std::string bounds = "choice";
    if (i < s.params.size())
      bounds = "[" + fmt(s.params[i].low) + ", " + fmt(s.params[i].high) + "] " + (s.params[i].log ? "log" : "linear");
    prow.push_back({"`" + keys[i] + "`", bounds, format_number(run.start[i]), format_number(best.x[i])});
  }
  rep.heading("Parameters");
  rep.table({"key", "bounds", "start", "best"}, prow);
  rep.heading("Objective");
  std::string terms;
  for (std::size_t i = 0; i < s.terms.size(); ++i)
    terms += std::string(i ? " + " : "") + fmt(s.terms[i].weight) + " " + metric_name(s.terms[i].metric) + " / " +
             fmt(norms[i].value) + " (" + norms[i].source + ")";
  for (const auto& c : s.constraints)
    terms += std::string(" + ") + fmt(c.weight) + " max(0, (" + metric_name(c.metric) + " - " + fmt(c.max) + ")/" +
             fmt(std::fabs(c.max)) + ")^2";
  rep.paragraph("Per draw: " + terms + "; a diverged draw scores " + fmt(s.divergence_penalty) +
                " (1 + unfinished fraction of the horizon); a censored metric scores weight x " +
                fmt(s.censored_score) + ". The objective is the mean over the draws.");
  std::vector<std::vector<std::string>> orow = {
      {"train (" + std::to_string(s.train.size()) + " draws)", fmt(res.train_start), fmt(res.train_best)}};
  if (res.test_start)
    orow.push_back({"test (" + std::to_string(s.test.size()) + " draws)", fmt(*res.test_start), fmt(*res.test_best)});
  rep.table({"set", "objective at start", "objective at best"}, orow);
  rep.heading("Metrics (mean over non-diverged training draws)");
  std::vector<std::vector<std::string>> mrow;
  for (const auto& def : metric_schema()) {
    if (!def.in_summary) continue;
    const json& a = summary["train"]["metrics"]["start"][def.name];
    const json& b = summary["train"]["metrics"]["best"][def.name];
    mrow.push_back({def.name, def.unit, a.is_null() ? fmt(std::nan("")) : fmt(a.get<double>()),
                    b.is_null() ? fmt(std::nan("")) : fmt(b.get<double>())});
  }
  rep.table({"metric", "unit", "start", "best"}, mrow);
  rep.figures_not_drawn(figures.report_note(opt.out));
  if (figures.ok() && !figures.files.empty()) {
    rep.heading("Figures");
    rep.image("figures/convergence.png", "best objective so far vs evaluation");
    rep.image("figures/tracking.png", "x-y path on " + s.train[0].label + ": start vs best gains");
  }
  rep.paragraph("Best gains: " + join_values(keys, best.x) + ". `best.json` runs as it is with `usvbench simulate`.");
  write_file_atomic(opt.out + "/report.md", rep.markdown());
  write_file_atomic(opt.out + "/report.html", rep.html());
}

}  // namespace

TuneResult finish_tune(const TuneSpec& s, const TuneOptions& opt, const TuneRun& run,
                       std::chrono::steady_clock::time_point t0) {
  const bool writer = task_distributor(opt.threads).is_writer();
  const OptimizerSettings& o = s.optimizer;
  const auto keys = tuned_keys(s);
  const std::vector<double> norm = values(run.norms);
  const std::vector<double> tf_train = t_finals(s.train), tf_test = t_finals(s.test);
  const Row& best = run.rows[static_cast<std::size_t>(run.best_index)];
  TuneResult res;
  res.start = run.start;
  res.best = best.x;
  res.evaluations = static_cast<long>(run.rows.size());
  res.replayed = run.replayed;
  res.complete = run.complete;

  // Collective under MPI: every process runs these.
  const auto m_train_start = run_draws(s, s.train, run.start, opt.threads);
  const auto m_train_best = run_draws(s, s.train, best.x, opt.threads);
  const Score sc_train_start = score_metrics(s, norm, m_train_start, tf_train);
  const Score sc_train_best = score_metrics(s, norm, m_train_best, tf_train);
  res.train_start = sc_train_start.objective;
  res.train_best = sc_train_best.objective;
  json summary = json::object();
  summary["fingerprint"] = run.fingerprint;
  summary["complete"] = res.complete;
  summary["evaluations"] = res.evaluations;
  summary["budget"] = o.budget;
  summary["best_evaluation"] = run.best_index;
  summary["best_objective_recorded"] = best.score.objective;
  summary["best_rerun_matches"] = sc_train_best.objective == best.score.objective;
  summary["algorithm"] = {{"algorithm", o.algorithm}, {"polish", o.polish}, {"seed", o.seed},
                          {"stage_results", run.stage_results}};
  json params = json::array();
  for (std::size_t i = 0; i < keys.size(); ++i) {
    json p = {{"key", keys[i]}, {"start", run.start[i]}, {"best", best.x[i]}};
    if (i < s.params.size()) {
      p["low"] = s.params[i].low;
      p["high"] = s.params[i].high;
      p["scale"] = s.params[i].log ? "log" : "linear";
    }
    params.push_back(p);
  }
  summary["parameters"] = params;
  json nz = json::array();
  for (std::size_t i = 0; i < s.terms.size(); ++i)
    nz.push_back({{"metric", metric_name(s.terms[i].metric)}, {"weight", s.terms[i].weight},
                  {"normaliser", run.norms[i].value}, {"source", run.norms[i].source}});
  summary["normalisers"] = nz;
  summary["train"] = {{"draws", s.train.size()},
                      {"objective", {{"start", sc_train_start.objective}, {"best", sc_train_best.objective}}},
                      {"metrics", {{"start", metric_means(m_train_start)}, {"best", metric_means(m_train_best)}}}};
  if (!s.test.empty()) {
    const auto m_test_start = run_draws(s, s.test, run.start, opt.threads);
    const auto m_test_best = run_draws(s, s.test, best.x, opt.threads);
    const Score a = score_metrics(s, norm, m_test_start, tf_test), b = score_metrics(s, norm, m_test_best, tf_test);
    res.test_start = a.objective;
    res.test_best = b.objective;
    summary["test"] = {{"draws", s.test.size()},
                       {"objective", {{"start", a.objective}, {"best", b.objective}}},
                       {"metrics", {{"start", metric_means(m_test_start)}, {"best", metric_means(m_test_best)}}}};
    summary["gap_test_minus_train"] = {{"start", a.objective - sc_train_start.objective},
                                       {"best", b.objective - sc_train_best.objective}};
  }
  if (!writer) {
    res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return res;
  }

  // best.json: the base scenario with the best gains, fully resolved.
  const json best_scenario = build_scenario(candidate_scenario(s, s.base, best.x)).resolved();
  write_file_atomic(opt.out + "/best.json", best_scenario.dump(2) + "\n");
  std::string hist = run.header + "\n";
  for (const auto& r : run.rows) hist += row_line(r) + "\n";
  write_file_atomic(opt.out + "/history.csv", hist);

  // Tracks of the start and best gains on the first training scenario, and the figures.
  FigureDraw figures;
  if (opt.figures) {
    RunOptions ro;
    ro.write_trajectory = true;
    run_to_dir(candidate_scenario(s, s.train[0].scenario, run.start), opt.out + "/tracks/start", ro);
    run_to_dir(candidate_scenario(s, s.train[0].scenario, best.x), opt.out + "/tracks/best", ro);
    figures = draw_figures(ResultKind::tune, opt.out);
  }
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  summary["wall_seconds"] = res.wall_seconds;
  summary["replayed_from_journal"] = run.replayed;
  write_report(s, opt, run, res, summary, figures);
  // summary.json last: it marks the folder a finished tune (experiments/io/result_kind.hpp), so a
  // signal or a failure before it leaves an unfinished folder that --resume completes.
  write_file_atomic(opt.out + "/summary.json", summary.dump(2) + "\n");
  throw_if_interrupted();  // Ctrl-C while drawing: the results and report are written, exit 130/143
  return res;
}

}  // namespace tune_detail
}  // namespace usv
