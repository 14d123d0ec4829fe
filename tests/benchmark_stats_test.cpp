// analysis/benchmark_stats against independent grounds: the normal quantile and
// the minimum detectable effect against scipy 1.10 (norm.ppf; the formula
// evaluated in Python, quoted), the MDE's power by simulation, the bootstrap
// intervals by coverage and by the normal approximation of a proportion, and
// the rank bootstrap by its limits (a dominating controller ranks first with
// probability 1; exchangeable ones each with 1/k on average).
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/benchmark_stats.hpp"
#include "core/random.hpp"

namespace usv::stats {
namespace {

TEST(BenchmarkStats, NormalQuantileMatchesScipy) {
  EXPECT_NEAR(normal_quantile(0.975), 1.959963984540054, 1e-13);    // norm.ppf(0.975)
  EXPECT_NEAR(normal_quantile(0.8), 0.8416212335729143, 1e-13);     // norm.ppf(0.8)
  EXPECT_NEAR(normal_quantile(1e-10), -6.361340902404056, 1e-11);   // norm.ppf(1e-10)
  EXPECT_NEAR(normal_quantile(1 - 0.05 / 12), 2.638257273476751, 1e-12);
  EXPECT_NEAR(normal_quantile(0.5), 0.0, 1e-15);
  EXPECT_THROW(normal_quantile(0.0), std::invalid_argument);
  EXPECT_THROW(normal_quantile(1.0), std::invalid_argument);
}

TEST(BenchmarkStats, MinimumDetectableEffectMatchesItsFormula) {
  // (norm.ppf(1 - a/2) + norm.ppf(0.8)) * sd / sqrt(n * 3 / pi), n = 128, sd = 1, a = 0.05 / 9
  EXPECT_NEAR(minimum_detectable_effect(128, 1.0, 0.05 / 9), 0.32693593850580027, 1e-12);
  EXPECT_NEAR(minimum_detectable_effect(128, 2.5, 0.05 / 9), 2.5 * 0.32693593850580027, 1e-12);
  EXPECT_TRUE(std::isnan(minimum_detectable_effect(0, 1.0, 0.05)));
}

TEST(BenchmarkStats, MinimumDetectableEffectHasItsPowerBySimulation) {
  // Normal differences shifted by the MDE: the signed-rank test rejects in about 80 % of samples.
  const int n = 60, reps = 600;
  const double alpha = 0.01, shift = minimum_detectable_effect(n, 1.0, alpha);
  rng::Rng g(5, "mde-power");
  int rejected = 0;
  for (int r = 0; r < reps; ++r) {
    std::vector<double> d(n);
    for (auto& x : d) x = shift + g.normal();
    rejected += wilcoxon_signed_rank(d).p_value <= alpha ? 1 : 0;
  }
  // binomial sd at 0.8: sqrt(0.16 / 600) = 0.016; the formula is asymptotic.
  EXPECT_NEAR(rejected / double(reps), 0.8, 0.06);
}

TEST(BenchmarkStats, BootstrapMedianIntervalCoversTheTrueMedian) {
  rng::Rng g(11, "median-coverage");
  const int reps = 200;
  int covered = 0;
  for (int r = 0; r < reps; ++r) {
    std::vector<double> x(101);
    for (auto& v : x) v = 3.0 + g.normal();  // true median 3
    const auto ci = bootstrap_median_ci(x, 300, 0.95, 99, static_cast<std::uint64_t>(r));
    EXPECT_EQ(ci.estimate, median(x));
    covered += ci.lower <= 3.0 && 3.0 <= ci.upper ? 1 : 0;
  }
  // nominal 0.95; binomial sd 0.015, the percentile bootstrap of a median runs slightly liberal/conservative
  EXPECT_NEAR(covered / double(reps), 0.95, 0.05);
  const auto a = bootstrap_median_ci({1, 2, 3, 4, 5}, 100, 0.9, 3), b = bootstrap_median_ci({1, 2, 3, 4, 5}, 100, 0.9, 3);
  EXPECT_EQ(a.lower, b.lower);
  EXPECT_EQ(a.upper, b.upper);
  EXPECT_TRUE(std::isnan(bootstrap_median_ci({}, 10, 0.9, 1).estimate));
}

TEST(BenchmarkStats, WinRateIntervalMatchesTheNormalIntervalOfAProportion) {
  // 280 wins of 400 pairs: the bootstrap interval of a proportion approaches p +- z sqrt(p (1 - p) / n).
  std::vector<double> a(400), b(400, 1.0);
  for (std::size_t i = 0; i < a.size(); ++i) a[i] = i < 280 ? 0.0 : 2.0;
  const auto ci = bootstrap_win_rate_ci(a, b, 4000, 0.95, 1);
  const double half = 1.959963984540054 * std::sqrt(0.7 * 0.3 / 400);
  EXPECT_DOUBLE_EQ(ci.estimate, 0.7);
  EXPECT_NEAR(ci.lower, 0.7 - half, 0.006);
  EXPECT_NEAR(ci.upper, 0.7 + half, 0.006);
  // Ties count 1/2: all tied gives 0.5 with a degenerate interval.
  const auto t = bootstrap_win_rate_ci(b, b, 100, 0.95, 1);
  EXPECT_EQ(t.estimate, 0.5);
  EXPECT_EQ(t.lower, 0.5);
  EXPECT_EQ(t.upper, 0.5);
}

TEST(BenchmarkStats, DominatingControllerRanksFirstWithProbabilityOne) {
  rng::Rng g(2, "dominating");
  std::vector<std::vector<double>> s(3, std::vector<double>(50));
  for (std::size_t c = 0; c < 3; ++c)
    for (auto& v : s[c]) v = (c == 1 ? 0.0 : 10.0 + 10.0 * static_cast<double>(c)) + g.normal();
  const auto r = bootstrap_ranks(s, 500, 0.95, 4);
  EXPECT_EQ(r.p_first[1], 1.0);
  EXPECT_EQ(r.p_first[0], 0.0);
  EXPECT_EQ(r.mean_rank[1], 1.0);
  EXPECT_EQ(r.mean_rank[0], 2.0);
  EXPECT_EQ(r.mean_rank[2], 3.0);
  EXPECT_EQ(r.rank_lower[2], 3.0);
  EXPECT_EQ(r.rank_upper[1], 1.0);
}

TEST(BenchmarkStats, ExchangeableControllersRankFirstWithProbabilityOneOverK) {
  const std::size_t k = 4;
  std::vector<double> mean_p(k, 0.0);
  const int datasets = 200;
  rng::Rng g(8, "exchangeable");
  for (int d = 0; d < datasets; ++d) {
    std::vector<std::vector<double>> s(k, std::vector<double>(32));
    for (auto& row : s)
      for (auto& v : row) v = g.normal();
    const auto r = bootstrap_ranks(s, 100, 0.95, 1, static_cast<std::uint64_t>(d));
    double sum = 0;
    for (std::size_t c = 0; c < k; ++c) {
      mean_p[c] += r.p_first[c] / datasets;
      sum += r.p_first[c];
    }
    EXPECT_NEAR(sum, 1.0, 1e-12);
  }
  // Per dataset p_first has sd <= 0.43 (a Bernoulli's at 1/4), so the mean of 200 has sd <= 0.031.
  for (std::size_t c = 0; c < k; ++c) EXPECT_NEAR(mean_p[c], 0.25, 0.1) << c;
  // Identical controllers tie in every resample: exactly 1/k and the middle rank.
  const std::vector<std::vector<double>> same(k, std::vector<double>{1.0, 2.0, 3.0});
  const auto r = bootstrap_ranks(same, 50, 0.95, 1);
  for (std::size_t c = 0; c < k; ++c) {
    EXPECT_DOUBLE_EQ(r.p_first[c], 0.25);
    EXPECT_DOUBLE_EQ(r.mean_rank[c], 2.5);
  }
}

}  // namespace
}  // namespace usv::stats
