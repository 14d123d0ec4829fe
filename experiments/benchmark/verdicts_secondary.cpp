// The secondary metrics of verdicts.json: descriptive only (no test, no
// verdict), in declared families, per task and controller under the chosen
// gains: the median over held-out draws under the order finite < never <
// diverged (an empty cell is "never"; null if no draw has a value), so that a cell whose median draw
// diverged says so instead of averaging it away.
#include "experiments/benchmark/analysis_internal.hpp"

namespace usv::bench_analysis {

namespace {

struct Family {
  const char* name;
  std::vector<Metric> metrics;
};

const std::vector<Family>& families() {
  using M = Metric;
  static const std::vector<Family> f = {
      {"tracking", {M::iae, M::rms_ep, M::rms_ep_steady, M::final_ep, M::settling_time}},
      {"effort", {M::effort_tau_u, M::effort_tau_r, M::peak_tau_u, M::peak_tau_r}},
      {"smoothness", {M::chattering_tau_u, M::chattering_tau_r}},
      {"saturation", {M::saturated_fraction, M::rate_saturated_fraction}},
      {"estimation", {M::dist_rms_error_u, M::dist_rms_error_v, M::dist_rms_error_r}},
  };
  return f;
}

// null when no draw has the metric (its column is absent or it is never defined).
json median_cell(const std::vector<DrawResult>& rs, Metric m) {
  bool any = false;
  for (const auto& r : rs) any = any || r.metrics.has(m);
  if (!any) return nullptr;
  std::vector<stats::Outcome> o;
  for (const auto& r : rs)
    o.push_back(r.diverged ? stats::Outcome::diverged()
                           : r.metrics.has(m) ? stats::Outcome::finite(r.metrics[m]) : stats::Outcome::never());
  const auto q = stats::outcome_percentile(o, 50);
  if (!q) return nullptr;
  if (q->cls != stats::OutcomeClass::finite) return stats::outcome_class_name(q->cls);
  return q->value;
}

}  // namespace

json secondary_json(const Inputs& in) {
  json fams = json::object();
  for (const auto& f : families()) {
    json names = json::array();
    for (Metric m : f.metrics) names.push_back(metric_name(m));
    fams[f.name] = names;
  }
  json rows = json::array();
  for (std::size_t t = 0; t < in.tasks.size(); ++t)
    for (std::size_t c = 0; c < in.controllers.size(); ++c) {
      const auto& rs = rows_of(in, static_cast<int>(t), static_cast<int>(c));
      json med = json::object();
      for (const auto& f : families())
        for (Metric m : f.metrics) med[metric_name(m)] = median_cell(rs, m);
      rows.push_back({{"task", in.tasks[t].name}, {"controller", in.controllers[c]}, {"median", med}});
    }
  return {{"descriptive", true},
          {"statistic", "median over held-out draws, order finite < never < diverged (chosen gains)"},
          {"families", fams},
          {"rows", rows}};
}

}  // namespace usv::bench_analysis
