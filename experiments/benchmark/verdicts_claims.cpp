// The paper's claims C1-C9 (analysis/claims.cpp tests them on single runs) on
// the held-out draws of every task, under the chosen gains. Each claim is a
// set of per-draw comparisons (docs/benchmark_statistics.md "Claims"):
//   paired claims (C1-C6, C8): on every task, for each metric, the proposed
//     controller against the claim's baseline under the order finite < never
//     < diverged (analysis/statistics.hpp outcomes), Wilcoxon signed-rank on
//     the outcome differences, Holm over the declared family "claims" (every
//     claim x task x metric tested); the entry holds when the adjusted p <=
//     alpha in the claim's direction, is contradicted when it is <= alpha in
//     the other, and is not shown otherwise;
//   C7 (estimation accuracy): per task and channel, the median over draws of
//     RMS(error)/RMS(disturbance) with its bootstrap CI against 0.2;
//   C9 (convergence): per task, the fraction of draws that settle in position
//     and velocity, its Wilson interval against 0.9.
// A claim holds when every entry holds, does not hold when none does, and
// partly holds otherwise; not testable when its baseline is not in the suite.
#include <cmath>

#include "analysis/benchmark_stats.hpp"
#include "analysis/report.hpp"
#include "experiments/benchmark/analysis_internal.hpp"

namespace usv::bench_analysis {

namespace {

struct ClaimDef {
  const char* id;
  const char* claim;
  const char* measurement;
  std::string baseline;  // "" for the single-controller claims C7 and C9
  std::vector<Metric> metrics;
};

std::vector<ClaimDef> claim_defs(const std::string& proposed) {
  using M = Metric;
  return {
      {"C1", "Tracks faster than the original SMC (sec. 4.1, Fig. 3a/4; sec. 4.2, Fig. 7)",
       "settling time of e_p into the band, per draw, vs smc", "smc", {M::settling_time}},
      {"C2", "Higher tracking accuracy than SMC (abstract, conclusion 3)", "RMS of e_p over the steady window, vs smc",
       "smc", {M::rms_ep_steady}},
      {"C3", "Velocity errors converge to zero faster than SMC (Fig. 3c, 4b, 7b)",
       "settling time of |(ue, ve)| into the velocity band, vs smc", "smc", {M::settling_time_velocity}},
      {"C4", "Suppresses input saturation compared with ref. [45] (sec. 4.1, Fig. 3d)",
       "fraction of time the command exceeds the actuator limits, vs nftsm", "nftsm", {M::saturated_fraction}},
      {"C5", "The BINN reduces the input values of the initial state (abstract)",
       "peak |tau_u| and peak |tau_r|, vs the ntsm ablation", "ntsm", {M::peak_tau_u, M::peak_tau_r}},
      {"C6", "Smooth inputs, chattering effectively solved by sat() (sec. 4.1, Fig. 3d)",
       "chattering (total variation per second) of tau_u and tau_r, vs smc", "smc",
       {M::chattering_tau_u, M::chattering_tau_r}},
      {"C7", "NESO estimates the disturbances accurately and quickly (Fig. 5, 8)",
       "median over draws of RMS(tau_d^ - tau_d) / RMS(tau_d) per channel, 95 % bootstrap CI against 0.2", "", {}},
      {"C8", "NESO is faster than the NDOB, which lags (sec. 4.1, Fig. 5c)",
       "RMS disturbance-estimate error per channel, vs the same controller with ndob", proposed + "-ndob",
       {M::dist_rms_error_u, M::dist_rms_error_v, M::dist_rms_error_r}},
      {"C9", "Position and velocity errors converge (to a bound) in finite time (sec. 3.4, conclusion 3)",
       "fraction of draws settling in position and velocity without divergence, Wilson 95 % interval against 0.9",
       "", {}},
  };
}

std::vector<stats::Outcome> outcomes(const std::vector<DrawResult>& rs, Metric m) {
  std::vector<stats::Outcome> o;
  for (const auto& r : rs)
    o.push_back(r.diverged ? stats::Outcome::diverged()
                           : r.metrics.has(m) ? stats::Outcome::finite(r.metrics[m]) : stats::Outcome::never());
  return o;
}

std::string combine(const std::vector<std::string>& entries) {
  std::size_t holds = 0;
  for (const auto& e : entries) holds += e == "holds" ? 1 : 0;
  if (entries.empty()) return "not testable";
  if (holds == entries.size()) return "holds";
  return holds == 0 ? "does not hold" : "partly";
}

// Against a threshold: holds if the interval lies below (C7) / above (C9) it.
std::string against(double lower, double upper, double threshold, bool below) {
  if (below) return upper < threshold ? "holds" : lower > threshold ? "contradicted" : "not shown";
  return lower > threshold ? "holds" : upper < threshold ? "contradicted" : "not shown";
}

}  // namespace

json claims_json(const Inputs& in) {
  const auto defs = claim_defs(in.proposed);
  struct Test {
    std::size_t claim;
    int t;
    Metric m;
    stats::WilcoxonResult w;
    double win;
  };
  std::vector<Test> tests;
  std::vector<double> p;
  for (std::size_t d = 0; d < defs.size(); ++d) {
    const int b = defs[d].baseline.empty() ? -1 : controller_index(in, defs[d].baseline);
    if (b < 0) continue;
    for (std::size_t t = 0; t < in.tasks.size(); ++t)
      for (Metric m : defs[d].metrics) {
        const auto oa = outcomes(rows(in, static_cast<int>(t), 0, in.chosen[0]), m);
        const auto ob = outcomes(rows(in, static_cast<int>(t), b, in.chosen[static_cast<std::size_t>(b)]), m);
        tests.push_back({d, static_cast<int>(t), m, stats::wilcoxon_signed_rank(stats::outcome_differences(oa, ob)),
                         stats::outcome_win_rate(oa, ob)});
        p.push_back(tests.back().w.p_value);
      }
  }
  const auto holm = p.empty() ? std::vector<double>{} : stats::holm_adjust(p);
  json out = json::array();
  for (std::size_t d = 0; d < defs.size(); ++d) {
    const ClaimDef& cd = defs[d];
    json entries = json::array();
    std::vector<std::string> outcomes_seen;
    auto add = [&](int t, const std::string& what, const std::string& outcome, json numbers) {
      outcomes_seen.push_back(outcome);
      numbers["task"] = task_label(in, t);
      numbers["measure"] = what;
      numbers["outcome"] = outcome;
      entries.push_back(numbers);
    };
    for (std::size_t i = 0; i < tests.size(); ++i) {
      if (tests[i].claim != d) continue;
      const auto& w = tests[i].w;
      const bool sig = holm[i] <= in.alpha && w.w_plus != w.w_minus;
      const std::string o = !sig ? "not shown" : w.w_plus < w.w_minus ? "holds" : "contradicted";
      add(tests[i].t, metric_name(tests[i].m), o,
          {{"wilcoxon_p", w.p_value}, {"holm_p", holm[i]}, {"win_rate", tests[i].win}});
    }
    const int c0 = in.chosen[0];
    if (std::string(cd.id) == "C7") {
      const Metric err[] = {Metric::dist_rms_error_u, Metric::dist_rms_error_v, Metric::dist_rms_error_r};
      const Metric rms[] = {Metric::dist_rms_u, Metric::dist_rms_v, Metric::dist_rms_r};
      for (std::size_t t = 0; t < in.tasks.size(); ++t)
        for (int ch = 0; ch < 3; ++ch) {
          std::vector<double> ratio;
          for (const auto& r : rows(in, static_cast<int>(t), 0, c0)) {
            const double e = r.metrics[err[ch]], s = r.metrics[rms[ch]];
            ratio.push_back(!r.diverged && std::isfinite(e) && s > 0 ? e / s : 1e300);  // diverged or undefined: above any threshold
          }
          const auto ci = stats::bootstrap_median_ci(ratio, kResamples, kLevel, kBootstrapSeed, 7000 + 3 * t + ch);
          add(static_cast<int>(t), metric_name(err[ch]), against(ci.lower, ci.upper, 0.2, true),
              {{"median_ratio", ci.estimate}, {"lower", ci.lower}, {"upper", ci.upper}});
        }
    }
    if (std::string(cd.id) == "C9") {
      for (std::size_t t = 0; t < in.tasks.size(); ++t) {
        long k = 0, n = 0;
        for (const auto& r : rows(in, static_cast<int>(t), 0, c0)) {
          ++n;
          k += !r.diverged && r.metrics.has(Metric::settling_time) && r.metrics.has(Metric::settling_time_velocity);
        }
        const auto wi = stats::wilson_interval(k, n);
        add(static_cast<int>(t), "settled fraction", against(wi.lower, wi.upper, 0.9, false),
            {{"settled", k}, {"draws", n}, {"lower", wi.lower}, {"upper", wi.upper}});
      }
    }
    out.push_back({{"id", cd.id},
                   {"claim", cd.claim},
                   {"measurement", cd.measurement},
                   {"baseline", cd.baseline.empty() ? json(nullptr) : json(cd.baseline)},
                   {"verdict", combine(outcomes_seen)},
                   {"entries", entries}});
  }
  return {{"family", {{"name", "claims"}, {"size", p.size()}, {"adjustment", "holm"}}}, {"results", out}};
}

}  // namespace usv::bench_analysis
