// The design check's smallest attainable p. Grounds: the exact null
// distribution of the signed-rank statistic (all 2^n sign patterns equally
// likely, the all-positive one is the extreme: p = 2 / 2^n), the issue's own
// arithmetic for compare (n = 8, family 48: 0.375), and scipy 1.10's
// wilcoxon(range(1, n+1), correction=True, method="approx") for n > 25.
#include <cmath>

#include <gtest/gtest.h>

#include "analysis/benchmark_design.hpp"

namespace usv::stats {
namespace {

TEST(BenchmarkDesign, ExactSmallestPIsTwoOverTwoToTheN) {
  for (int n = 1; n <= 25; ++n) EXPECT_DOUBLE_EQ(wilcoxon_smallest_p(n), std::ldexp(2.0, -n)) << n;
  EXPECT_DOUBLE_EQ(wilcoxon_smallest_p(1), 1.0);
  EXPECT_DOUBLE_EQ(wilcoxon_smallest_p(0), 1.0);
}

TEST(BenchmarkDesign, NormalApproximationMatchesScipy) {
  EXPECT_NEAR(wilcoxon_smallest_p(30) / 1.8253714563612074e-06, 1.0, 1e-9);
  EXPECT_NEAR(wilcoxon_smallest_p(50) / 7.790492207218421e-10, 1.0, 1e-9);
  EXPECT_NEAR(wilcoxon_smallest_p(128) / 9.625835953810687e-23, 1.0, 1e-9);
}

TEST(BenchmarkDesign, HolmFamilyOfTheFormerCompareCannotConclude) {
  // The design of the retired `usvbench compare`: 8 held-out draws, 3 controllers x 16 metrics.
  EXPECT_DOUBLE_EQ(smallest_attainable_holm_p(8, 48), 0.375);
  EXPECT_DOUBLE_EQ(smallest_attainable_holm_p(4, 48), 1.0);  // capped
  EXPECT_LT(smallest_attainable_holm_p(128, 18), 1e-20);
  EXPECT_DOUBLE_EQ(smallest_attainable_holm_p(10, 0), 1.0);
}

}  // namespace
}  // namespace usv::stats
