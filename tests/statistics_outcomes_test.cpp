// analysis/statistics: the Wilson score interval, Holm's step-down and the
// censored-order outcome helpers (order percentiles, paired differences, win
// rate) against their formulas worked by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "analysis/statistics.hpp"
#include "core/params.hpp"

namespace usv::stats {
namespace {

// Wilson score interval from its formula (Wilson 1927), computed here.
Interval wilson_by_hand(double k, double n) {
  const double z = 1.959963984540054, p = k / n;
  const double centre = (p + z * z / (2 * n)) / (1 + z * z / n);
  const double half = z / (1 + z * z / n) * std::sqrt(p * (1 - p) / n + z * z / (4 * n * n));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

TEST(StatisticsProportion, WilsonIntervalMatchesTheFormulaAndPublishedValues) {
  for (auto [k, n] : {std::pair<long, long>{0, 10}, {5, 10}, {10, 10}, {1, 3}, {37, 200}}) {
    const Interval w = wilson_interval(k, n), h = wilson_by_hand(k, n);
    EXPECT_NEAR(w.lower, h.lower, 1e-15) << k << "/" << n;
    EXPECT_NEAR(w.upper, h.upper, 1e-15) << k << "/" << n;
  }
  // The same cases rounded to 4 decimals as R prints them: prop.test(k, 10, correct = FALSE)$conf.int
  EXPECT_NEAR(wilson_interval(0, 10).lower, 0.0, 1e-15);
  EXPECT_NEAR(wilson_interval(0, 10).upper, 0.2775, 5e-5);
  EXPECT_NEAR(wilson_interval(5, 10).lower, 0.2366, 5e-5);
  EXPECT_NEAR(wilson_interval(5, 10).upper, 0.7634, 5e-5);
  EXPECT_NEAR(wilson_interval(10, 10).lower, 0.7225, 5e-5);
  EXPECT_NEAR(wilson_interval(10, 10).upper, 1.0, 1e-15);
  EXPECT_EQ(wilson_interval(0, 0).lower, 0.0);
  EXPECT_EQ(wilson_interval(0, 0).upper, 1.0);
  EXPECT_THROW(wilson_interval(11, 10), std::invalid_argument);
  EXPECT_THROW(wilson_interval(-1, 10), std::invalid_argument);
}

TEST(StatisticsMultiple, HolmStepDownByHand) {
  // p = 0.01, 0.04, 0.03, 0.005, m = 4. Sorted: 0.005 (x4 = 0.02), 0.01 (x3 =
  // 0.03), 0.03 (x2 = 0.06), 0.04 (x1 = 0.04, raised to the running max 0.06).
  const auto adj = holm_adjust({0.01, 0.04, 0.03, 0.005});
  ASSERT_EQ(adj.size(), 4u);
  EXPECT_NEAR(adj[0], 0.03, 1e-15);
  EXPECT_NEAR(adj[1], 0.06, 1e-15);
  EXPECT_NEAR(adj[2], 0.06, 1e-15);
  EXPECT_NEAR(adj[3], 0.02, 1e-15);
  // Capped at 1; a single test is unchanged; empty family.
  const auto big = holm_adjust({0.5, 0.6});
  EXPECT_EQ(big[0], 1.0);
  EXPECT_EQ(big[1], 1.0);
  EXPECT_EQ(holm_adjust({0.2})[0], 0.2);
  EXPECT_TRUE(holm_adjust({}).empty());
  EXPECT_THROW(holm_adjust({0.1, NAN}), std::invalid_argument);
}

TEST(StatisticsOutcomes, OrderPercentilesDifferencesAndWinRate) {
  const Outcome f1 = Outcome::finite(1), f2 = Outcome::finite(2), nv = Outcome::never(), dv = Outcome::diverged();
  EXPECT_EQ(compare_outcomes(f1, f2), -1);
  EXPECT_EQ(compare_outcomes(f2, nv), -1);
  EXPECT_EQ(compare_outcomes(nv, dv), -1);
  EXPECT_EQ(compare_outcomes(dv, dv), 0);
  EXPECT_EQ(compare_outcomes(nv, nv), 0);
  EXPECT_EQ(compare_outcomes(Outcome::finite(1e300), nv), -1);
  // Percentiles: finite part interpolated as numpy; beyond, the class.
  const std::vector<Outcome> x = {dv, f2, nv, f1, Outcome::finite(3)};  // sorted: 1 2 3 never diverged
  EXPECT_EQ(outcome_percentile(x, 0)->value, 1.0);
  EXPECT_EQ(outcome_percentile(x, 25)->value, 2.0);
  EXPECT_EQ(outcome_percentile(x, 37.5)->value, 2.5);
  EXPECT_EQ(outcome_percentile(x, 50)->value, 3.0);
  EXPECT_EQ(outcome_percentile(x, 60)->cls, OutcomeClass::never);  // between 3 and never
  EXPECT_EQ(outcome_percentile(x, 75)->cls, OutcomeClass::never);
  EXPECT_EQ(outcome_percentile(x, 80)->cls, OutcomeClass::diverged);
  EXPECT_EQ(outcome_percentile(x, 100)->cls, OutcomeClass::diverged);
  EXPECT_FALSE(outcome_percentile({}, 50).has_value());
  // Differences: signs by the order, ties within a class are zero.
  const auto d = outcome_differences({f1, nv, dv, nv, dv, f2}, {f2, f1, nv, nv, dv, dv});
  EXPECT_EQ(d, (std::vector<double>{-1.0, INFINITY, INFINITY, 0.0, 0.0, -INFINITY}));
  // Wilcoxon on them: the infinite pairs tie above the finite one.
  const WilcoxonResult w = wilcoxon_signed_rank(d);
  EXPECT_EQ(w.n, 4);
  EXPECT_DOUBLE_EQ(w.w_plus, 6.0);   // ranks 2, 3, 4 averaged: 3 + 3
  EXPECT_DOUBLE_EQ(w.w_minus, 4.0);  // 1 + 3
  EXPECT_DOUBLE_EQ(outcome_win_rate({f1, nv, dv, nv}, {f2, f1, nv, nv}), (1 + 0 + 0 + 0.5) / 4);
  EXPECT_TRUE(std::isnan(outcome_win_rate({}, {})));
}

}  // namespace
}  // namespace usv::stats
