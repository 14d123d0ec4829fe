#include "analysis/sweep_report.hpp"

#include <cmath>

namespace usv {

namespace {

const MetricSummary* find_metric(const ConfigSummary& c, Metric m) {
  for (const auto& x : c.metrics)
    if (x.metric == m) return &x;
  return nullptr;
}

std::string pct(double x) { return std::isfinite(x) ? fmt(100.0 * x, 3) + " %" : "—"; }
std::string ci(double lo, double hi) { return std::isfinite(lo) ? "[" + fmt(lo) + ", " + fmt(hi) + "]" : "—"; }
std::string p_cell(double p) { return std::isfinite(p) ? fmt(p, 3) : "—"; }

// The metrics shown in the report (all are in the summary files).
const Metric kReportMetrics[] = {Metric::iae,        Metric::rms_ep_steady, Metric::final_ep,        Metric::settling_time,
                                 Metric::peak_tau_u, Metric::peak_tau_r,    Metric::chattering_tau_r, Metric::dist_rms_error_r};
const Metric kPairedMetrics[] = {Metric::iae,           Metric::rms_ep_steady, Metric::final_ep,
                                 Metric::settling_time, Metric::peak_tau_r,    Metric::chattering_tau_r};

}  // namespace

std::string outcome_cell(const std::optional<stats::Outcome>& o, int digits) {
  if (!o) return "—";
  if (o->cls == stats::OutcomeClass::finite) return fmt(o->value, digits);
  return stats::outcome_class_name(o->cls);
}

Report sweep_report(long runs, std::uint64_t master_seed, const SweepSummary& s, const std::vector<std::string>& figures) {
  Report r("usvbench Monte Carlo sweep");
  r.paragraph(std::to_string(runs) + " runs x " + std::to_string(s.configs.size()) + " configurations, master seed " +
              std::to_string(master_seed) + ". Run i draws the same sea state, model error and initial state for every "
              "configuration (common random numbers), so comparisons are paired. The plant uses the perturbed vessel "
              "(model_error), the controller and observer keep the nominal one.");
  r.heading("How failures are counted");
  r.paragraph(failure_counting_text());
  r.paragraph("Bootstrap: " + std::to_string(s.bootstrap.resamples) + " resamples, " + fmt(100 * s.bootstrap.level, 3) +
              " % percentile intervals (sweep file key statistics.bootstrap). Divergence rate = diverged / finished "
              "runs with a 95 % Wilson score interval.");
  r.heading("Per configuration");
  std::vector<std::vector<std::string>> rows;
  for (const auto& c : s.per_config)
    rows.push_back({c.name, std::to_string(c.runs), std::to_string(c.diverged), std::to_string(c.invalid),
                    pct(c.divergence_rate),
                    "[" + pct(c.divergence_wilson95.lower) + ", " + pct(c.divergence_wilson95.upper) + "]"});
  r.table({"configuration", "runs", "diverged", "invalid draw", "divergence rate", "95 % Wilson interval"}, rows);
  for (Metric id : kReportMetrics) {
    rows.clear();
    for (const auto& c : s.per_config) {
      const MetricSummary* m = find_metric(c, id);
      if (!m) continue;
      rows.push_back({c.name, std::to_string(m->finite), std::to_string(m->never), std::to_string(m->diverged),
                      outcome_cell(m->median), outcome_cell(m->p5), outcome_cell(m->p95), fmt(m->mean), fmt(m->std),
                      ci(m->mean_ci.lower, m->mean_ci.upper)});
    }
    r.heading(std::string("Metric ") + metric_name(id) + " [" + metric_def(id).unit + "]", 3);
    r.table({"configuration", "finite", "never", "diverged", "median", "p5", "p95", "mean (finite)", "std (finite)",
             "CI of mean (finite)"},
            rows);
  }
  if (s.configs.size() > 1) {
    r.heading("Paired comparison against " + s.configs[0]);
    r.paragraph("Per run, configuration against " + s.configs[0] + " under the order above. win rate = fraction of "
                "runs where the configuration is better (lower), ties count half; wins/ties/losses count the runs. "
                "Mean difference (configuration - " + s.configs[0] + ") and its bootstrap CI use the runs where "
                "both are finite. Two-sided Wilcoxon signed-rank p-value over all pairs (a pair in a worse class has "
                "the sign of the order and a magnitude above every finite difference), raw and Holm-adjusted over "
                "the family of all " + std::to_string(s.family_size) +
                " (configuration, metric) comparisons of the sweep (paired.csv lists them all).");
    rows.clear();
    for (const auto& p : s.paired) {
      bool shown = false;
      for (Metric m : kPairedMetrics) shown = shown || m == p.metric;
      if (!shown) continue;
      rows.push_back({s.configs[p.config], metric_name(p.metric), std::to_string(p.pairs),
                      std::to_string(p.wins) + "/" + std::to_string(p.ties) + "/" + std::to_string(p.losses),
                      p_cell(p.win_rate), fmt(p.mean_difference), ci(p.difference_ci.lower, p.difference_ci.upper),
                      p.in_family ? p_cell(p.wilcoxon.p_value) : "—", p_cell(p.p_holm)});
    }
    r.table({"configuration", "metric", "pairs", "wins/ties/losses", "win rate", "mean difference (finite)", "CI",
             "Wilcoxon p", "Holm p"},
            rows);
  }
  if (!figures.empty()) {
    r.heading("Figures");
    for (const auto& fig : figures) r.image("figures/" + fig, fig);
  }
  return r;
}

}  // namespace usv
