// summary.json/csv and paired.json/csv of a sweep (formats in sweep_summary.hpp and README.md).
#include <cmath>
#include "analysis/numbers.hpp"

#include "analysis/sweep_summary.hpp"
#include "core/params.hpp"

namespace usv {

namespace {

std::string cell(double x) { return std::isfinite(x) ? format_number(x) : std::string(); }

// A rank statistic: its value (null unless finite) and what it is.
const char* outcome_word(const std::optional<stats::Outcome>& o) {
  return o ? stats::outcome_class_name(o->cls) : "none";
}
double outcome_value(const std::optional<stats::Outcome>& o) {
  return o && o->cls == stats::OutcomeClass::finite ? o->value : std::nan("");
}

json bootstrap_json(const stats::BootstrapParams& b) { return {{"resamples", b.resamples}, {"level", b.level}}; }

json metric_json(const MetricSummary& m) {
  json j;
  j["finite"] = m.finite;
  j["never"] = m.never;
  j["diverged"] = m.diverged;
  j["left_out"] = m.left_out;
  j["mean"] = finite_or_null(m.mean);
  j["std"] = finite_or_null(m.std);
  j["mean_ci"] = {finite_or_null(m.mean_ci.lower), finite_or_null(m.mean_ci.upper)};
  for (const auto& [name, q] : {std::pair<const char*, const std::optional<stats::Outcome>*>{"p5", &m.p5},
                                {"median", &m.median},
                                {"p95", &m.p95}}) {
    j[name] = finite_or_null(outcome_value(*q));
    j[std::string(name) + "_outcome"] = outcome_word(*q);  // finite | never | diverged | none (no runs)
  }
  return j;
}

}  // namespace

std::string summary_json(const SweepSummary& s) {
  json out;
  out["statistics"] = {{"bootstrap", bootstrap_json(s.bootstrap)},
                       {"divergence_interval", "Wilson score, 95 %"},
                       {"failures", failure_counting_text()}};
  json cs = json::object();
  for (const auto& c : s.per_config) {
    json cj;
    cj["runs"] = c.runs;
    cj["ok"] = c.ok;
    cj["diverged"] = c.diverged;
    cj["invalid"] = c.invalid;
    cj["divergence_rate"] = finite_or_null(c.divergence_rate);
    cj["divergence_rate_wilson95"] = {c.divergence_wilson95.lower, c.divergence_wilson95.upper};
    json mj;
    for (const auto& m : c.metrics) mj[metric_name(m.metric)] = metric_json(m);
    cj["metrics"] = mj;
    cs[c.name] = cj;
  }
  out["configurations"] = cs;
  return out.dump(2) + "\n";
}

std::string summary_csv(const SweepSummary& s) {
  std::string o =
      "config,metric,runs,finite,never,diverged,left_out,mean,std,mean_ci_low,mean_ci_high,ci_level,p5,p5_outcome,"
      "median,median_outcome,p95,p95_outcome,divergence_rate,divergence_wilson95_low,divergence_wilson95_high\n";
  for (const auto& c : s.per_config)
    for (const auto& m : c.metrics) {
      o += c.name + "," + metric_name(m.metric) + "," + std::to_string(c.runs) + "," + std::to_string(m.finite) + "," +
           std::to_string(m.never) + "," + std::to_string(m.diverged) + "," + std::to_string(m.left_out) + "," +
           cell(m.mean) + "," + cell(m.std) + "," + cell(m.mean_ci.lower) + "," + cell(m.mean_ci.upper) + "," +
           format_number(s.bootstrap.level);
      for (const auto* q : {&m.p5, &m.median, &m.p95}) o += "," + cell(outcome_value(*q)) + "," + outcome_word(*q);
      o += "," + cell(c.divergence_rate) + "," + format_number(c.divergence_wilson95.lower) + "," +
           format_number(c.divergence_wilson95.upper) + "\n";
    }
  return o;
}

std::string paired_json(const SweepSummary& s) {
  json out;
  out["reference"] = s.configs.empty() ? json(nullptr) : json(s.configs[0]);
  out["family"] = {{"size", s.family_size},
                   {"members", "every (configuration, metric) comparison below with pairs > 0"},
                   {"correction", "Holm step-down Bonferroni on the Wilcoxon p-values"}};
  out["bootstrap"] = bootstrap_json(s.bootstrap);
  out["failures"] = failure_counting_text();
  json cs = json::object();
  for (const auto& p : s.paired) {
    json e;
    e["pairs"] = p.pairs;
    e["finite_pairs"] = p.finite_pairs;
    e["wins"] = p.wins;
    e["ties"] = p.ties;
    e["losses"] = p.losses;
    e["win_rate"] = finite_or_null(p.win_rate);  // fraction of runs where this configuration is better, ties 1/2
    e["mean_difference"] = finite_or_null(p.mean_difference);  // finite pairs only
    e["difference_ci"] = {finite_or_null(p.difference_ci.lower), finite_or_null(p.difference_ci.upper)};
    e["wilcoxon_p"] = p.in_family ? finite_or_null(p.wilcoxon.p_value) : json(nullptr);
    e["wilcoxon_p_holm"] = finite_or_null(p.p_holm);
    e["wilcoxon_exact"] = p.wilcoxon.exact;
    cs[s.configs[p.config]][metric_name(p.metric)] = e;
  }
  out["comparisons"] = cs;
  return out.dump(2) + "\n";
}

std::string paired_csv(const SweepSummary& s) {
  std::string o =
      "config,reference,metric,pairs,finite_pairs,wins,ties,losses,win_rate,mean_difference,ci_low,ci_high,ci_level,"
      "wilcoxon_p,wilcoxon_p_holm,family_size\n";
  for (const auto& p : s.paired) {
    o += s.configs[p.config] + "," + s.configs[0] + "," + metric_name(p.metric) + "," + std::to_string(p.pairs) + "," +
         std::to_string(p.finite_pairs) + "," + std::to_string(p.wins) + "," + std::to_string(p.ties) + "," +
         std::to_string(p.losses) + "," + cell(p.win_rate) + "," + cell(p.mean_difference) + "," +
         cell(p.difference_ci.lower) + "," + cell(p.difference_ci.upper) + "," + format_number(s.bootstrap.level) + "," +
         (p.in_family ? cell(p.wilcoxon.p_value) : std::string()) + "," + cell(p.p_holm) + "," +
         std::to_string(s.family_size) + "\n";
  }
  return o;
}

}  // namespace usv
