// analysis/statistics against values computed independently with numpy 1.24 /
// scipy 1.10 (and, for the exact Wilcoxon p-value, brute-force enumeration of
// all 2^n sign patterns) on fixed samples, the bootstrap by its coverage on
// simulated samples, and the ECDF. The Wilson / Holm / censored-order helpers
// are in statistics_outcomes_test.cpp. The Python used is in the comments.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/statistics.hpp"
#include "core/params.hpp"
#include "core/random.hpp"

namespace usv::stats {
namespace {

// x = [3.1, -0.4, 2.7, 5.9, 1.2, 0.0, 4.4, 2.2, -1.8, 3.3, 7.5, 0.9]
const std::vector<double> kX = {3.1, -0.4, 2.7, 5.9, 1.2, 0.0, 4.4, 2.2, -1.8, 3.3, 7.5, 0.9};

TEST(StatisticsSummary, MeanStdMedianPercentilesMatchNumpy) {
  // x.mean(), x.std(ddof=1), np.median(x)
  EXPECT_NEAR(mean(kX), 2.4166666666666665, 1e-15);
  EXPECT_NEAR(sample_std(kX), 2.6733816968344977, 1e-14);
  EXPECT_NEAR(median(kX), 2.4500000000000002, 1e-15);
  // np.percentile(x, p) (method='linear')
  const std::vector<double> ps = {0, 10, 25, 33.3, 50, 75, 90, 95, 100};
  const std::vector<double> expected = {-1.8, -0.35999999999999999, 0.67500000000000004, 1.0988999999999998,
                                        2.4500000000000002, 3.5750000000000002, 5.7500000000000009,
                                        6.6199999999999992, 7.5};
  const auto got = percentiles(kX, ps);
  ASSERT_EQ(got.size(), ps.size());
  for (std::size_t i = 0; i < ps.size(); ++i) {
    EXPECT_NEAR(got[i], expected[i], 1e-13) << "p = " << ps[i];
    EXPECT_NEAR(percentile(kX, ps[i]), expected[i], 1e-13) << "p = " << ps[i];
  }
  // Odd and even counts, single value.
  EXPECT_EQ(median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_EQ(median({4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_EQ(percentile({5.0}, 37.0), 5.0);
}

TEST(StatisticsSummary, EdgeCases) {
  EXPECT_TRUE(std::isnan(mean({})));
  EXPECT_TRUE(std::isnan(sample_std({1.0})));
  EXPECT_TRUE(std::isnan(median({})));
  EXPECT_THROW(percentile(kX, 101.0), std::invalid_argument);
  EXPECT_THROW(percentile(kX, -1.0), std::invalid_argument);
  EXPECT_EQ(finite_only({1.0, NAN, 2.0, INFINITY, -3.0}), (std::vector<double>{1.0, 2.0, -3.0}));
  EXPECT_EQ(sample_std({2.0, 2.0, 2.0}), 0.0);
}

TEST(StatisticsBootstrap, IsDeterministicInItsSeedAndHandlesEdgeCases) {
  const ConfidenceInterval ci = bootstrap_mean_ci(kX, 1000, 0.95, 42);
  EXPECT_NEAR(ci.estimate, 2.4166666666666665, 1e-15);
  EXPECT_LT(ci.lower, ci.estimate);
  EXPECT_GT(ci.upper, ci.estimate);
  EXPECT_EQ(ci.resamples, 1000);
  EXPECT_EQ(ci.level, 0.95);
  const ConfidenceInterval again = bootstrap_mean_ci(kX, 1000, 0.95, 42);
  EXPECT_EQ(ci.lower, again.lower);
  EXPECT_EQ(ci.upper, again.upper);
  const ConfidenceInterval other = bootstrap_mean_ci(kX, 1000, 0.95, 43);
  EXPECT_TRUE(other.lower != ci.lower || other.upper != ci.upper);
  const ConfidenceInterval one = bootstrap_mean_ci({4.0}, 100, 0.95, 1);
  EXPECT_EQ(one.lower, 4.0);
  EXPECT_EQ(one.upper, 4.0);
  EXPECT_TRUE(std::isnan(bootstrap_mean_ci({}, 100).lower));
  EXPECT_THROW(bootstrap_mean_ci(kX, 0), std::invalid_argument);
  EXPECT_THROW(bootstrap_mean_ci(kX, 100, 1.0), std::invalid_argument);
}

TEST(StatisticsBootstrap, NinetyFivePercentIntervalCoversTheTrueMeanAboutNinetyFivePercentOfTheTime) {
  // K = 1000 independent samples of n = 50 draws from N(3, 2^2) (seeded), each
  // with its 95 % percentile-bootstrap CI of the mean (B = 1000). The number of
  // intervals covering 3 is Binomial(K, c) with c the true coverage; for c =
  // 0.95 its standard error is sqrt(0.95 * 0.05 / K) = 0.0069. The percentile
  // bootstrap under-covers slightly at n = 50 (its interval is about
  // sqrt((n-1)/n) of the t interval's width: coverage ~ 0.94), so we accept
  // 0.95 +- 4 standard errors = [0.922, 0.978]; a broken interval (wrong
  // quantiles, level ignored, no resampling) lands far outside.
  const int K = 1000, n = 50;
  const double mu = 3.0, se = std::sqrt(0.95 * 0.05 / K);
  int covered = 0, covered90 = 0;
  for (int k = 0; k < K; ++k) {
    rng::Rng g(2024, "coverage-sample", static_cast<std::uint64_t>(k));
    std::vector<double> x(n);
    for (auto& v : x) v = g.normal(mu, 2.0);
    const ConfidenceInterval ci = bootstrap_mean_ci(x, 1000, 0.95, rng::derive_seed(7, "coverage-bootstrap", k));
    covered += ci.lower <= mu && mu <= ci.upper;
    const ConfidenceInterval c90 = bootstrap_mean_ci(x, 1000, 0.90, rng::derive_seed(8, "coverage-bootstrap", k));
    covered90 += c90.lower <= mu && mu <= c90.upper;
  }
  const double c = static_cast<double>(covered) / K;
  EXPECT_NEAR(c, 0.95, 4 * se) << covered << " of " << K;
  // The level is honoured: a 90 % interval covers about 90 % (SE 0.0095, same allowance).
  EXPECT_NEAR(static_cast<double>(covered90) / K, 0.90, 4 * std::sqrt(0.9 * 0.1 / K)) << covered90;
}

TEST(StatisticsBootstrap, WidthAgreesWithTheNormalTheoryInterval) {
  // n = 400 normal draws: the bootstrap interval ~ mean +- 1.96 s / sqrt(n).
  rng::Rng g(9, "sample");
  std::vector<double> x(400);
  for (auto& v : x) v = g.normal(10.0, 3.0);
  const ConfidenceInterval ci = bootstrap_mean_ci(x, 4000, 0.95, 7);
  const double half = 1.959963984540054 * sample_std(x) / std::sqrt(400.0);
  EXPECT_NEAR((ci.upper - ci.lower) / (2 * half), 1.0, 0.08);
  EXPECT_NEAR(0.5 * (ci.upper + ci.lower), mean(x), 0.15 * half);
}

TEST(StatisticsBootstrap, ParamsValidateNamesTheKey) {
  BootstrapParams p;
  p.resamples = 0;
  try {
    p.validate("montecarlo.bootstrap");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("montecarlo.bootstrap.resamples"), std::string::npos);
  }
  p.resamples = 10;
  p.level = 1.5;
  EXPECT_THROW(p.validate("b"), InputError);
}

TEST(StatisticsPaired, DifferencesAndWinRate) {
  const std::vector<double> a = {12.1, 10.4, 15.3, 9.8, 11.0, 13.7, 10.9, 14.2, 12.6, 9.5};
  const std::vector<double> b = {11.3, 10.9, 13.8, 9.8, 10.1, 12.2, 11.4, 12.7, 11.1, 9.9};
  const auto d = paired_differences(a, b);
  ASSERT_EQ(d.size(), 10u);
  EXPECT_EQ(d[3], 0.0);
  EXPECT_NEAR(d[0], 0.8, 1e-12);
  // a < b in 3 pairs, one tie: (3 + 0.5) / 10.
  EXPECT_DOUBLE_EQ(win_rate(a, b), 0.35);
  EXPECT_DOUBLE_EQ(win_rate(b, a), 0.65);
  EXPECT_THROW(paired_differences(a, {1.0}), std::invalid_argument);
  EXPECT_THROW(win_rate(a, {1.0}), std::invalid_argument);
  EXPECT_TRUE(std::isnan(win_rate({}, {})));
}

TEST(StatisticsWilcoxon, NormalApproximationWithZerosAndTiesMatchesScipy) {
  // scipy.stats.wilcoxon(a, b, zero_method='wilcox', method='approx', correction=True)
  //   -> statistic 6.0, pvalue 0.055610505066571315
  // d = a - b has one zero (dropped) and tied |d| (1.5 x4, 0.5 x2).
  const std::vector<double> a = {12.1, 10.4, 15.3, 9.8, 11.0, 13.7, 10.9, 14.2, 12.6, 9.5};
  const std::vector<double> b = {11.3, 10.9, 13.8, 9.8, 10.1, 12.2, 11.4, 12.7, 11.1, 9.9};
  const WilcoxonResult r = wilcoxon_signed_rank(a, b);
  EXPECT_EQ(r.n, 9);
  EXPECT_EQ(r.n_zero, 1);
  EXPECT_TRUE(r.ties);
  EXPECT_FALSE(r.exact);
  EXPECT_DOUBLE_EQ(r.w_plus, 39.0);
  EXPECT_DOUBLE_EQ(r.w_minus, 6.0);
  EXPECT_DOUBLE_EQ(r.statistic, 6.0);
  EXPECT_NEAR(r.p_value, 0.055610505066571315, 1e-12);
}

TEST(StatisticsWilcoxon, ExactSmallSampleMatchesBruteForceEnumeration) {
  // d = a2 - b2, 9 distinct non-zero |d|; W+ = 40, W- = 5. Brute force over the
  // 2^9 sign patterns: #{W+ <= 5} = 10, p = 2 * 10 / 512 = 0.0390625
  // (= scipy.stats.wilcoxon(a2, b2, method='exact').pvalue).
  const std::vector<double> a2 = {1.83, 0.50, 1.62, 2.48, 1.68, 1.88, 1.55, 3.06, 1.30};
  const std::vector<double> b2 = {0.878, 0.647, 0.598, 2.05, 1.06, 1.29, 1.06, 3.14, 1.29};
  const WilcoxonResult r = wilcoxon_signed_rank(a2, b2);
  EXPECT_TRUE(r.exact);
  EXPECT_FALSE(r.ties);
  EXPECT_EQ(r.n, 9);
  EXPECT_DOUBLE_EQ(r.statistic, 5.0);
  EXPECT_DOUBLE_EQ(r.w_plus, 40.0);
  EXPECT_DOUBLE_EQ(r.p_value, 0.0390625);
  EXPECT_DOUBLE_EQ(wilcoxon_exact_cdf(9, 5.0), 10.0 / 512.0);
  EXPECT_DOUBLE_EQ(wilcoxon_exact_cdf(9, 45.0), 1.0);
  EXPECT_DOUBLE_EQ(wilcoxon_exact_cdf(9, -1.0), 0.0);
  EXPECT_DOUBLE_EQ(wilcoxon_exact_cdf(3, 1.0), 2.0 / 8.0);  // {} and {1}
}

TEST(StatisticsWilcoxon, TwentyPairsExactAndApproximate) {
  // d3 = np.round(np.random.default_rng(5).normal(0.4, 1, 20), 3), no ties.
  // scipy.stats.wilcoxon(d3, method='exact')  -> statistic 88.0, pvalue 0.5458755493164062
  // scipy.stats.wilcoxon(d3, method='approx', correction=True) -> pvalue 0.5379017473312591
  const std::vector<double> d3 = {-0.402, -0.924, 0.152, 0.82,  1.536, 0.51,  -0.153, -0.385, 1.149, 2.035,
                                  0.673,  -0.833, -0.558, 2.0,  0.603, -1.332, 0.316, -0.763, -0.229, -0.088};
  const WilcoxonResult ex = wilcoxon_signed_rank(d3);
  EXPECT_TRUE(ex.exact);
  EXPECT_DOUBLE_EQ(ex.statistic, 88.0);
  EXPECT_NEAR(ex.p_value, 0.5458755493164062, 1e-14);
  const WilcoxonResult ap = wilcoxon_signed_rank(d3, /*exact_max_n=*/0);
  EXPECT_FALSE(ap.exact);
  EXPECT_NEAR(ap.p_value, 0.5379017473312591, 1e-12);
}

TEST(StatisticsWilcoxon, DegenerateCases) {
  const WilcoxonResult all_zero = wilcoxon_signed_rank(std::vector<double>{0.0, 0.0, 0.0});
  EXPECT_EQ(all_zero.n, 0);
  EXPECT_EQ(all_zero.n_zero, 3);
  EXPECT_EQ(all_zero.p_value, 1.0);
  // One positive difference: p = 2 * P(W+ <= 0) = 2 * 1/2 = 1.
  EXPECT_EQ(wilcoxon_signed_rank(std::vector<double>{2.0}).p_value, 1.0);
  // Large symmetric sample: p near 1; shifted sample: p tiny.
  std::vector<double> sym, shifted;
  for (int i = 1; i <= 100; ++i) {
    sym.push_back(i % 2 ? i * 0.01 : -i * 0.01 - 0.001);
    shifted.push_back(i * 0.01 + 0.3);
  }
  EXPECT_GT(wilcoxon_signed_rank(sym).p_value, 0.5);
  EXPECT_LT(wilcoxon_signed_rank(shifted).p_value, 1e-15);
}

TEST(StatisticsEcdf, StepFunction) {
  // np.mean(x <= v) for v in [-2, -1.8, 0, 2.2, 2.5, 7.5, 8]
  const EmpiricalCdf F(kX);
  EXPECT_EQ(F(-2.0), 0.0);
  EXPECT_DOUBLE_EQ(F(-1.8), 1.0 / 12);
  EXPECT_DOUBLE_EQ(F(0.0), 0.25);
  EXPECT_DOUBLE_EQ(F(2.2), 0.5);
  EXPECT_DOUBLE_EQ(F(2.5), 0.5);
  EXPECT_EQ(F(7.5), 1.0);
  EXPECT_EQ(F(8.0), 1.0);
  const EmpiricalCdf G({1.0, 2.0, 2.0, 3.0});
  const auto steps = G.steps();
  ASSERT_EQ(steps.size(), 3u);
  EXPECT_EQ(steps[1].x, 2.0);
  EXPECT_EQ(steps[1].F, 0.75);
  EXPECT_EQ(steps[2].F, 1.0);
  EXPECT_EQ(EmpiricalCdf({})(1.0), 0.0);
}

}  // namespace
}  // namespace usv::stats
