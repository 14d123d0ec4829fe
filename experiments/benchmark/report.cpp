// report.md and report.html of a benchmark folder: the design check, the
// verdicts, the leaderboard per task and overall, the tuning spread, the
// paper's claims on held-out draws, and the figures of analysis/plot_benchmark.py.
#include <cmath>

#include "analysis/report.hpp"
#include "experiments/benchmark/analysis_internal.hpp"

namespace usv::bench_analysis {

namespace {

double num(const json& j) { return j.is_number() ? j.get<double>() : std::nan(""); }
std::string ci(const json& j, int digits = 4) {
  if (j.is_null()) return "—";
  return fmt(num(j["estimate"]), digits) + " [" + fmt(num(j["lower"]), digits) + ", " + fmt(num(j["upper"]), digits) + "]";
}
std::string pct(const json& j) {
  return fmt(100 * num(j["estimate"]), 3) + " % [" + fmt(100 * num(j["lower"]), 3) + ", " + fmt(100 * num(j["upper"]), 3) + "]";
}

const char* caption_of(const std::string& file) {
  if (file.rfind("scores", 0) == 0) return "held-out score per draw, box per controller (chosen gains)";
  if (file.rfind("rank", 0) == 0) return "bootstrap probability of ranking first, per task and overall";
  if (file.rfind("convergence", 0) == 0) return "best training objective so far vs evaluation, one line per tuning seed";
  if (file.rfind("tracking", 0) == 0) return "x-y path of held-out draw 0 under the chosen gains, every controller";
  return "figure";
}

}  // namespace

std::pair<std::string, std::string> report_documents(const Inputs& in, const json& lb, const json& v,
                                                     const std::vector<std::string>& figure_files,
                                                     const std::string& figures_note) {
  Report rep("usvbench benchmark: " + in.proposed + " against every baseline on held-out draws");
  std::string tasks;
  for (const auto& t : in.tasks)
    tasks += (tasks.empty() ? "" : ", ") + t.name + " (weight " + fmt(t.weight) + ", " + std::to_string(t.heldout) + " draws)";
  rep.paragraph("Tasks: " + tasks + ". Every controller ran on the same held-out draws (common random numbers) with "
                "the gains of its best training score among " + std::to_string(in.seeds.size()) +
                " tuning seeds. The primary endpoint is the per-draw score (lower is better); overall is the "
                "task-weighted mean of the scores of draw i of every task (docs/benchmark_statistics.md).");
  rep.heading("Design");
  std::string design = "Primary family: " + std::to_string(in.family.size()) + " comparisons (Holm), alpha " +
                       fmt(in.alpha) + "; the smallest attainable adjusted p of this design is " + fmt(in.smallest_p, 3) + ".";
  if (in.forced)
    design += " This run was forced (`--force`)" +
              std::string(in.smallest_p < in.alpha ? "." : ": the design cannot reach significance, so no verdict "
                                                           "below can read \"better\" or \"worse\".");
  rep.paragraph(design);
  rep.heading("Verdicts");
  rep.paragraph("Difference = " + in.proposed + " minus baseline (negative: " + in.proposed +
                " better), median over draws with its 95 % bootstrap interval; win rate = fraction of draws " +
                in.proposed + " scores lower (ties 1/2); minimum detectable effect at power 0.8 and alpha / family size.");
  std::vector<std::vector<std::string>> rows;
  for (const auto& c : v["comparisons"])
    rows.push_back({c["baseline"].get<std::string>(), c["task"].get<std::string>(), ci(c["median_difference"]),
                    ci(c["win_rate"], 3), fmt(num(c["wilcoxon"]["p"]), 3), fmt(num(c["holm_p"]), 3),
                    fmt(num(c["minimum_detectable_effect"]), 3), c["verdict"].get<std::string>(),
                    c["tuning"].get<std::string>()});
  rep.table({"baseline", "task", "median difference", "win rate", "p", "p (Holm)", "MDE", in.proposed, "tuning"}, rows);
  rep.heading("Leaderboard");
  rep.paragraph("Median held-out score with its bootstrap interval, divergence rate with its Wilson interval, win rate "
                "against " + in.proposed + ", probability of ranking first and mean rank (bootstrap over draws), and "
                "the min / median / max over tuning seeds of the held-out median score.");
  rows.clear();
  for (const auto& r : lb["rows"])
    rows.push_back({r["task"].get<std::string>(), r["controller"].get<std::string>(), ci(r["median_score"]),
                    pct(r["divergence_rate"]), ci(r["win_rate_vs_proposed"], 3), fmt(num(r["p_rank1"]), 3),
                    ci(r["mean_rank"], 3),
                    fmt(num(r["tuning_spread"]["min"])) + " / " + fmt(num(r["tuning_spread"]["median"])) + " / " +
                        fmt(num(r["tuning_spread"]["max"]))});
  rep.table({"task", "controller", "median score", "diverged", "win rate vs " + in.proposed, "P(rank 1)", "mean rank",
             "tuning seeds min / median / max"},
            rows);
  rep.heading("The paper's claims on held-out draws");
  rep.paragraph("Each claim as per-draw comparisons on every task (rules: docs/benchmark_statistics.md); paired "
                "entries Holm-adjusted over the family \"claims\" of " +
                std::to_string(v["claims"]["family"]["size"].get<std::size_t>()) + " tests.");
  rows.clear();
  for (const auto& c : v["claims"]["results"]) {
    std::string detail;
    for (const auto& e : c["entries"])
      detail += (detail.empty() ? "" : "; ") + e["task"].get<std::string>() + " " + e["measure"].get<std::string>() +
                ": " + e["outcome"].get<std::string>();
    rows.push_back({c["id"].get<std::string>(), c["claim"].get<std::string>(), c["measurement"].get<std::string>(),
                    c["verdict"].get<std::string>(), detail.empty() ? "—" : detail});
  }
  rep.table({"id", "claim", "measurement", "verdict", "per task"}, rows);
  rep.heading("Secondary metrics (descriptive)");
  rep.paragraph("Median over held-out draws under the chosen gains (never-settled and diverged draws rank worst); "
                "no test, no verdict. Families and every metric: verdicts.json \"secondary\".");
  const char* shown[] = {"rms_ep_steady", "settling_time", "effort_tau_u", "peak_tau_u", "chattering_tau_u",
                         "saturated_fraction"};
  rows.clear();
  for (const auto& r : v["secondary"]["rows"]) {
    std::vector<std::string> row = {r["task"].get<std::string>(), r["controller"].get<std::string>()};
    for (const char* m : shown) {
      const json& x = r["median"][m];
      row.push_back(x.is_string() ? x.get<std::string>() : fmt(num(x)));
    }
    rows.push_back(row);
  }
  std::vector<std::string> head = {"task", "controller"};
  for (const char* m : shown) head.push_back(m);
  rep.table(head, rows);
  if (figures_note.empty()) {
    rep.heading("Figures");
    for (const auto& f : figure_files) rep.image("figures/" + f, caption_of(f));
  }
  rep.figures_not_drawn(figures_note);
  return {rep.markdown(), rep.html()};
}

}  // namespace usv::bench_analysis
