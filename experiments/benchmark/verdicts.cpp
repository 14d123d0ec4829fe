// verdicts.json: the proposed controller against every baseline on the primary
// endpoint (the per-draw score), per task and overall, over the declared
// primary family (design.json family.primary), with Holm's adjustment, the
// verdict under the chosen gains and under each tuning seed's gains, and the
// paper's claims (verdicts_claims.cpp). Rules: docs/benchmark_statistics.md.
#include <set>

#include "analysis/benchmark_design.hpp"
#include "analysis/benchmark_stats.hpp"
#include "experiments/benchmark/analysis_internal.hpp"

namespace usv::bench_analysis {

namespace {

json interval_json(const stats::ConfidenceInterval& ci) {
  return {{"estimate", ci.estimate}, {"lower", ci.lower}, {"upper", ci.upper}};
}

// The per-member raw p values of the primary family, and their Holm adjustment,
// with controller c's gains of seed k_of(c).
template <class SeedOf>
std::vector<Paired> family_tests(const Inputs& in, SeedOf k_of, bool with_bootstrap, std::vector<double>& holm) {
  std::vector<Paired> out;
  std::vector<double> p;
  const double alpha_b = in.alpha / static_cast<double>(in.family.size());
  for (std::size_t m = 0; m < in.family.size(); ++m) {
    const auto& fm = in.family[m];
    const int t = task_index(in, fm.task), b = controller_index(in, fm.baseline);
    out.push_back(paired(scores(in, t, 0, k_of(0)), scores(in, t, b, k_of(b)), m, alpha_b, with_bootstrap));
    p.push_back(out.back().wilcoxon.p_value);
  }
  holm = stats::holm_adjust(p);
  return out;
}

}  // namespace

Paired paired(const std::vector<double>& a, const std::vector<double>& b, std::uint64_t stream, double alpha_bonferroni,
              bool with_bootstrap) {
  Paired r;
  const auto d = stats::paired_differences(a, b);
  r.n = static_cast<int>(d.size());
  r.wilcoxon = stats::wilcoxon_signed_rank(d);
  // Tied differences take the normal approximation, whose p can fall below the exact
  // floor 2 / 2^n (every sign pattern has probability 2^-n, ties or not): no p below it.
  if (r.wilcoxon.n >= 1 && r.wilcoxon.n <= 25)
    r.wilcoxon.p_value = std::max(r.wilcoxon.p_value, stats::wilcoxon_smallest_p(r.wilcoxon.n));
  r.sd_difference = stats::sample_std(d);
  r.mde = stats::minimum_detectable_effect(r.n, r.sd_difference, alpha_bonferroni);
  if (with_bootstrap) {
    r.median_difference = stats::bootstrap_median_ci(d, kResamples, kLevel, kBootstrapSeed, stream);
    r.win_rate = stats::bootstrap_win_rate_ci(a, b, kResamples, kLevel, kBootstrapSeed, stream);
  }
  return r;
}

// A design that cannot reach alpha (run with --force) concludes nothing.
std::string verdict_of(const stats::WilcoxonResult& w, double p_adjusted, double alpha, bool can_conclude) {
  if (can_conclude && p_adjusted <= alpha && w.w_plus != w.w_minus) return w.w_plus < w.w_minus ? "better" : "worse";
  return "not distinguishable at alpha";
}

json verdicts_json(const Inputs& in) {
  std::vector<double> holm;
  const auto chosen = family_tests(in, [&](int c) { return in.chosen[static_cast<std::size_t>(c)]; }, true, holm);
  // The same family under each tuning seed's gains (seed k for every controller).
  std::vector<std::vector<Paired>> by_seed;
  std::vector<std::vector<double>> holm_by_seed(in.seeds.size());
  for (std::size_t k = 0; k < in.seeds.size(); ++k)
    by_seed.push_back(family_tests(in, [&](int) { return static_cast<int>(k); }, false, holm_by_seed[k]));
  json comps = json::array();
  for (std::size_t m = 0; m < in.family.size(); ++m) {
    const auto& fm = in.family[m];
    const Paired& r = chosen[m];
    const std::string v = verdict_of(r.wilcoxon, holm[m], in.alpha, in.smallest_p < in.alpha);
    std::set<std::string> seen = {v};
    json per_seed = json::array();
    for (std::size_t k = 0; k < in.seeds.size(); ++k) {
      const std::string vk = verdict_of(by_seed[k][m].wilcoxon, holm_by_seed[k][m], in.alpha, in.smallest_p < in.alpha);
      seen.insert(vk);
      per_seed.push_back({{"tuning_seed", json::parse(in.seeds[k])},
                          {"wilcoxon_p", by_seed[k][m].wilcoxon.p_value},
                          {"holm_p", holm_by_seed[k][m]},
                          {"verdict", vk}});
    }
    const bool robust = seen.size() == 1;
    const std::string side = v == "better" ? " is better than " : v == "worse" ? " is worse than " : " and ";
    std::string statement = in.proposed + side + fm.baseline + (v.rfind("not", 0) == 0 ? " are not distinguishable at alpha" : "") +
                            (fm.task == "overall" ? " overall" : " on " + fm.task);
    if (!robust) statement += " (not robust to tuning)";
    comps.push_back({{"baseline", fm.baseline},
                     {"task", fm.task},
                     {"n", r.n},
                     {"median_difference", interval_json(r.median_difference)},
                     {"win_rate", interval_json(r.win_rate)},
                     {"wilcoxon", {{"p", r.wilcoxon.p_value}, {"w_plus", r.wilcoxon.w_plus},
                                   {"w_minus", r.wilcoxon.w_minus}, {"n_nonzero", r.wilcoxon.n},
                                   {"exact", r.wilcoxon.exact}}},
                     {"holm_p", holm[m]},
                     {"minimum_detectable_effect", r.mde},
                     {"verdict", v},
                     {"tuning", robust ? "robust" : "not robust to tuning"},
                     {"by_tuning_seed", per_seed},
                     {"statement", statement}});
  }
  json j = {{"proposed", in.proposed},
            {"endpoint", "score (per draw, lower is better); overall: the task-weighted mean per draw index"},
            {"difference", in.proposed + " minus baseline (negative: " + in.proposed + " scores lower, i.e. better)"},
            {"alpha", in.alpha},
            {"forced", in.forced},
            {"smallest_attainable_adjusted_p", in.smallest_p},
            {"can_conclude", in.smallest_p < in.alpha},
            {"family", {{"name", "primary"}, {"size", in.family.size()}, {"adjustment", "holm"}}},
            {"bootstrap", {{"resamples", kResamples}, {"level", kLevel}, {"seed", kBootstrapSeed}}},
            {"minimum_detectable_effect", {{"power", 0.8}, {"alpha", "alpha / family size"}}},
            {"comparisons", comps}};
  j["claims"] = claims_json(in);
  j["secondary"] = secondary_json(in);
  return j;
}

}  // namespace usv::bench_analysis
