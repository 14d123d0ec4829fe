// Sweep statistics on synthetic rows (no simulation): every run counts.
// Expected values follow from the definitions in sweep_summary.hpp by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "analysis/sweep_report.hpp"
#include "analysis/sweep_summary.hpp"
#include "core/random.hpp"

namespace usv {
namespace {

RunRecord ok(long run, std::size_t config, double iae, double settling) {
  RunRecord r;
  r.run = run;
  r.config = config;
  r.status = RowStatus::ok;
  r.metrics[Metric::iae] = iae;
  r.metrics[Metric::settling_time] = settling;  // NaN: never settled
  return r;
}
RunRecord diverged(long run, std::size_t config) {
  RunRecord r;
  r.run = run;
  r.config = config;
  r.status = RowStatus::diverged;
  r.metrics.diverged = true;
  r.metrics[Metric::iae] = 0.01;  // small because the run stopped early: must not count as good
  return r;
}

const PairedComparison& paired(const SweepSummary& s, std::size_t config, Metric m) {
  for (const auto& p : s.paired)
    if (p.config == config && p.metric == m) return p;
  throw std::runtime_error("no comparison");
}
const MetricSummary& metric(const SweepSummary& s, std::size_t config, Metric m) {
  for (const auto& x : s.per_config[config].metrics)
    if (x.metric == m) return x;
  throw std::runtime_error("no metric");
}

const double kNever = std::nan("");
const stats::BootstrapParams kB{200, 0.95};

// Reference "steady": iae 10 in each of 10 runs. "fragile": diverges on runs
// 0-4 (the hard draws), iae 1 (better) on runs 5-9.
std::vector<RunRecord> fragile_rows() {
  std::vector<RunRecord> rows;
  for (long i = 0; i < 10; ++i) {
    rows.push_back(ok(i, 0, 10.0, 50.0));
    rows.push_back(i < 5 ? diverged(i, 1) : ok(i, 1, 1.0, 20.0));
  }
  return rows;
}

TEST(SweepSummary, AConfigurationThatDivergesOnHalfTheDrawsCannotWin) {
  const SweepSummary s = summarise_sweep({"steady", "fragile"}, 1, kB, fragile_rows());
  const PairedComparison& p = paired(s, 1, Metric::iae);
  EXPECT_EQ(p.pairs, 10);
  EXPECT_EQ(p.wins, 5);
  EXPECT_EQ(p.losses, 5);
  EXPECT_LE(p.win_rate, 0.5);
  EXPECT_DOUBLE_EQ(p.win_rate, 0.5);
  // Medians: steady 10; fragile's sorted outcomes are 1 x5, diverged x5, the
  // median interpolates between the 5th and 6th: diverged.
  ASSERT_TRUE(metric(s, 1, Metric::iae).median);
  EXPECT_EQ(metric(s, 1, Metric::iae).median->cls, stats::OutcomeClass::diverged);
  EXPECT_EQ(metric(s, 0, Metric::iae).median->value, 10.0);
  // Wilcoxon: 5 pairs -9 (ranks 1-5, average 3) and 5 pairs +inf (ranks 6-10,
  // average 8): W+ = 40 > W- = 15, fragile is the worse side.
  EXPECT_DOUBLE_EQ(p.wilcoxon.w_plus, 40.0);
  EXPECT_DOUBLE_EQ(p.wilcoxon.w_minus, 15.0);
  // The mean is over finite values only, and says how many were left out.
  const MetricSummary& m = metric(s, 1, Metric::iae);
  EXPECT_EQ(m.finite, 5);
  EXPECT_EQ(m.diverged, 5);
  EXPECT_DOUBLE_EQ(m.mean, 1.0);
  EXPECT_DOUBLE_EQ(p.mean_difference, -9.0);
  EXPECT_EQ(p.finite_pairs, 5);
  // One more divergence and it loses outright.
  auto rows = fragile_rows();
  rows[11] = diverged(5, 1);
  const SweepSummary s6 = summarise_sweep({"steady", "fragile"}, 1, kB, rows);
  EXPECT_DOUBLE_EQ(paired(s6, 1, Metric::iae).win_rate, 0.4);
  EXPECT_GT(paired(s6, 1, Metric::iae).wilcoxon.w_plus, paired(s6, 1, Metric::iae).wilcoxon.w_minus);
}

TEST(SweepSummary, NeverSettledIsWorseThanAnySettledRunAndBetterThanDiverged) {
  std::vector<RunRecord> rows;
  // run 0: reference settles at 500 s, config 1 never settles, config 2 diverges
  // run 1: reference never settles, config 1 settles at 3 s, config 2 never settles
  rows.push_back(ok(0, 0, 1, 500.0));
  rows.push_back(ok(0, 1, 1, kNever));
  rows.push_back(diverged(0, 2));
  rows.push_back(ok(1, 0, 1, kNever));
  rows.push_back(ok(1, 1, 1, 3.0));
  rows.push_back(ok(1, 2, 1, kNever));
  const SweepSummary s = summarise_sweep({"ref", "slow", "bad"}, 1, kB, rows);
  const PairedComparison& slow = paired(s, 1, Metric::settling_time);
  EXPECT_EQ(slow.wins, 1);    // run 1: 3 s beats never
  EXPECT_EQ(slow.losses, 1);  // run 0: never loses to 500 s
  const PairedComparison& bad = paired(s, 2, Metric::settling_time);
  EXPECT_EQ(bad.losses, 1);  // run 0: diverged loses to 500 s
  EXPECT_EQ(bad.ties, 1);    // run 1: never vs never ties
  EXPECT_DOUBLE_EQ(bad.win_rate, 0.25);
  const MetricSummary& m = metric(s, 1, Metric::settling_time);
  EXPECT_EQ(m.never, 1);
  EXPECT_EQ(m.finite, 1);
  EXPECT_DOUBLE_EQ(m.mean, 3.0);
  EXPECT_EQ(m.median->cls, stats::OutcomeClass::never);  // between 3 and +inf
  EXPECT_EQ(m.p5->cls, stats::OutcomeClass::never);      // 3 interpolated towards +inf
  EXPECT_EQ(outcome_cell(m.median), "never");
  // A censored metric reads "never"; an absent one (iae here is defined) would be left out.
  RunRecord r = ok(0, 0, kNever, kNever);
  EXPECT_FALSE(outcome_of(r, Metric::iae).has_value());
  EXPECT_EQ(outcome_of(r, Metric::settling_time)->cls, stats::OutcomeClass::never);
  r.status = RowStatus::invalid;
  EXPECT_FALSE(outcome_of(r, Metric::settling_time).has_value());
}

TEST(SweepSummary, DivergenceRateFamilyAndBootstrapStreams) {
  const SweepSummary s = summarise_sweep({"steady", "fragile"}, 42, kB, fragile_rows());
  EXPECT_DOUBLE_EQ(s.per_config[1].divergence_rate, 0.5);
  const auto w = stats::wilson_interval(5, 10);
  EXPECT_EQ(s.per_config[1].divergence_wilson95.lower, w.lower);
  EXPECT_EQ(s.per_config[1].divergence_wilson95.upper, w.upper);
  EXPECT_EQ(s.diverged, 5);
  // Family: the comparisons with pairs. The rows set iae and settling_time;
  // settling_time_velocity is censored, so its nulls are "never" and it has
  // pairs too; the other (absent) metrics are left out.
  EXPECT_EQ(s.family_size, 3);
  std::vector<double> raw;
  for (const auto& p : s.paired) {
    EXPECT_EQ(p.in_family, p.metric == Metric::iae || p.metric == Metric::settling_time ||
                               p.metric == Metric::settling_time_velocity)
        << metric_name(p.metric);
    if (!p.in_family) {
      EXPECT_TRUE(std::isnan(p.p_holm));
      continue;
    }
    raw.push_back(p.wilcoxon.p_value);
  }
  // Holm over those 3 p-values, in order: the smallest times 3, ...
  const auto adj = stats::holm_adjust(raw);
  std::size_t k = 0;
  for (const auto& p : s.paired)
    if (p.in_family) {
      EXPECT_EQ(p.p_holm, adj[k++]);
      EXPECT_GE(p.p_holm, p.wilcoxon.p_value);
    }
  EXPECT_LE(*std::min_element(adj.begin(), adj.end()), 3 * *std::min_element(raw.begin(), raw.end()) + 1e-15);
  // The documented bootstrap stream: derive_seed(master, "bootstrap/<config>/<metric>").
  const auto ci = stats::bootstrap_mean_ci({1, 1, 1, 1, 1}, kB.resamples, kB.level,
                                           rng::derive_seed(42, (std::string("bootstrap/fragile/") + metric_name(Metric::iae)).c_str()));
  EXPECT_EQ(metric(s, 1, Metric::iae).mean_ci.lower, ci.lower);
  std::vector<RunRecord> noisy;
  for (long i = 0; i < 20; ++i) noisy.push_back(ok(i, 0, 1.0 + 0.37 * ((i * 7) % 11), 1.0));
  const SweepSummary a = summarise_sweep({"x"}, 42, kB, noisy);
  std::vector<double> v;
  for (const auto& r : noisy) v.push_back(r.metrics[Metric::iae]);
  const auto ref = stats::bootstrap_mean_ci(v, kB.resamples, kB.level, rng::derive_seed(42, (std::string("bootstrap/x/") + metric_name(Metric::iae)).c_str()));
  EXPECT_EQ(metric(a, 0, Metric::iae).mean_ci.lower, ref.lower);
  EXPECT_EQ(metric(a, 0, Metric::iae).mean_ci.upper, ref.upper);
  EXPECT_NE(metric(summarise_sweep({"x"}, 43, kB, noisy), 0, Metric::iae).mean_ci.lower, ref.lower);
}

TEST(SweepSummary, WritersSayNeverAndDivergedAndReportExplainsIt) {
  const SweepSummary s = summarise_sweep({"steady", "fragile"}, 1, kB, fragile_rows());
  const std::string js = summary_json(s), pj = paired_json(s), csv = summary_csv(s);
  EXPECT_NE(js.find("\"median_outcome\": \"diverged\""), std::string::npos);
  EXPECT_NE(js.find("\"median\": null"), std::string::npos);
  EXPECT_NE(pj.find("\"wilcoxon_p_holm\""), std::string::npos);
  EXPECT_NE(pj.find("\"size\": " + std::to_string(s.family_size)), std::string::npos);
  EXPECT_NE(csv.find(",diverged,"), std::string::npos);
  const std::string md = sweep_report(10, 1, s, {}).markdown();
  EXPECT_NE(md.find("How failures are counted"), std::string::npos);
  EXPECT_NE(md.find("ranks worse than any finished run"), std::string::npos);
  EXPECT_NE(md.find("Holm"), std::string::npos);
}

}  // namespace
}  // namespace usv
