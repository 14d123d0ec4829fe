// leaderboard.json and leaderboard.csv: per task and overall, per controller
// (under its chosen gains), the median held-out score with its bootstrap CI,
// the divergence rate with its Wilson interval, the win rate against the
// proposed controller with its bootstrap CI, the probability of ranking first
// and the mean rank with its CI (bootstrap over draws), and the spread of the
// held-out median score over the tuning seeds' gains.
#include <cmath>
#include "analysis/numbers.hpp"

#include "analysis/benchmark_stats.hpp"
#include "experiments/benchmark/analysis_internal.hpp"

namespace usv::bench_analysis {

namespace {

json task_rows(const Inputs& in, int t) {
  const std::size_t nc = in.controllers.size();
  std::vector<std::vector<double>> s(nc);
  for (std::size_t c = 0; c < nc; ++c) s[c] = scores(in, t, static_cast<int>(c), in.chosen[c]);
  const std::uint64_t stream = static_cast<std::uint64_t>(t + 1) * 1000;
  const auto ranks = stats::bootstrap_ranks(s, kResamples, kLevel, kBootstrapSeed, stream);
  json out = json::array();
  for (std::size_t c = 0; c < nc; ++c) {
    const auto med = stats::bootstrap_median_ci(s[c], kResamples, kLevel, kBootstrapSeed, stream + c);
    const auto [dk, dn] = divergences(in, t, static_cast<int>(c), in.chosen[c]);
    const auto wi = stats::wilson_interval(dk, dn);
    json win = nullptr;
    if (c > 0) {
      const auto w = stats::bootstrap_win_rate_ci(s[c], s[0], kResamples, kLevel, kBootstrapSeed, stream + c);
      win = {{"estimate", w.estimate}, {"lower", w.lower}, {"upper", w.upper}};
    }
    std::vector<double> seed_medians;
    for (std::size_t k = 0; k < in.seeds.size(); ++k)
      seed_medians.push_back(stats::median(scores(in, t, static_cast<int>(c), static_cast<int>(k))));
    const auto q = stats::percentiles(seed_medians, {0, 50, 100});
    out.push_back({{"controller", in.controllers[c]},
                   {"task", task_label(in, t)},
                   {"n", s[c].size()},
                   {"tuning_seed", json::parse(in.seeds[static_cast<std::size_t>(in.chosen[c])])},
                   {"median_score", {{"estimate", finite_or_null(med.estimate)}, {"lower", finite_or_null(med.lower)}, {"upper", finite_or_null(med.upper)}}},
                   {"divergence_rate", {{"estimate", dn ? double(dk) / double(dn) : 0.0}, {"diverged", dk}, {"draws", dn},
                                        {"lower", wi.lower}, {"upper", wi.upper}}},
                   {"win_rate_vs_proposed", win},
                   {"p_rank1", ranks.p_first[c]},
                   {"mean_rank", {{"estimate", ranks.mean_rank[c]}, {"lower", ranks.rank_lower[c]},
                                  {"upper", ranks.rank_upper[c]}}},
                   {"tuning_spread", {{"min", finite_or_null(q[0])}, {"median", finite_or_null(q[1])}, {"max", finite_or_null(q[2])}}}});
  }
  return out;
}

std::string cell(const json& v) {
  if (v.is_null()) return "";
  if (v.is_number_float()) return format_number(v.get<double>());
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

}  // namespace

json leaderboard_json(const Inputs& in) {
  json rows = json::array();
  for (int t = 0; t <= static_cast<int>(in.tasks.size()); ++t) {
    const int task = t == static_cast<int>(in.tasks.size()) ? -1 : t;
    for (auto& r : task_rows(in, task)) rows.push_back(std::move(r));
  }
  return {{"proposed", in.proposed},
          {"score", "per held-out draw, lower is better; overall: the task-weighted mean per draw index"},
          {"bootstrap", {{"resamples", kResamples}, {"level", kLevel}, {"seed", kBootstrapSeed}}},
          {"rows", rows}};
}

std::string leaderboard_csv(const json& lb) {
  std::string s =
      "controller,task,n,tuning_seed,median_score,median_score_lower,median_score_upper,divergence_rate,"
      "divergence_lower,divergence_upper,win_rate_vs_proposed,win_rate_lower,win_rate_upper,p_rank1,mean_rank,"
      "mean_rank_lower,mean_rank_upper,seed_median_min,seed_median_median,seed_median_max\n";
  for (const auto& r : lb["rows"]) {
    const json& w = r["win_rate_vs_proposed"];
    const json none = nullptr;
    const json cells[] = {r["controller"], r["task"], r["n"], r["tuning_seed"],
                          r["median_score"]["estimate"], r["median_score"]["lower"], r["median_score"]["upper"],
                          r["divergence_rate"]["estimate"], r["divergence_rate"]["lower"], r["divergence_rate"]["upper"],
                          w.is_null() ? none : w["estimate"], w.is_null() ? none : w["lower"], w.is_null() ? none : w["upper"],
                          r["p_rank1"], r["mean_rank"]["estimate"], r["mean_rank"]["lower"], r["mean_rank"]["upper"],
                          r["tuning_spread"]["min"], r["tuning_spread"]["median"], r["tuning_spread"]["max"]};
    bool first = true;
    for (const auto& c : cells) {
      s += (first ? "" : ",") + cell(c);
      first = false;
    }
    s += "\n";
  }
  return s;
}

}  // namespace usv::bench_analysis
