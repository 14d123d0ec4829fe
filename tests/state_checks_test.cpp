// The run loop's state checks (experiments/sim/state_checks.hpp) against their
// definitions, written here element by element: all_within(x, lim) is
// "every |x_i| <= lim" (false for NaN), all_finite(x) is Eigen's allFinite(),
// on NaN, inf, the bound and its neighbours, every length up to
// kMaxStateSize and every position of the offending entry; first_divergent
// names the first offending entry.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "experiments/sim/state_checks.hpp"

namespace usv {
namespace {

TEST(StateChecks, ChecksEqualTheirDefinitionsOnEveryLengthAndPosition) {
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  const double big = std::numeric_limits<double>::max();
  const double lim = 1e6;
  for (int n = 0; n <= kMaxStateSize; ++n) {
    for (int pos = 0; pos < std::max(n, 1); ++pos) {
      for (double bad : {0.5, -0.5, lim, -lim, std::nextafter(lim, inf), -std::nextafter(lim, inf), 1e300, -big,
                         inf, -inf, nan, -nan}) {
        StateVec x = StateVec::Constant(n, 0.25);
        if (n > 0) x[pos] = bad;
        bool within = true, finite = true;
        for (int i = 0; i < n; ++i) {
          within &= std::fabs(x[i]) <= lim;
          finite &= std::isfinite(x[i]);
        }
        EXPECT_EQ(all_within(x, lim), within) << "n=" << n << " pos=" << pos << " value " << bad;
        EXPECT_EQ(all_finite(x), finite) << "n=" << n << " pos=" << pos << " value " << bad;
        EXPECT_EQ(all_finite(x), x.allFinite()) << "n=" << n << " pos=" << pos << " value " << bad;
        EXPECT_EQ(all_within(x, big), x.allFinite()) << "n=" << n << " pos=" << pos << " value " << bad;
      }
    }
  }
}


TEST(StateChecks, DivergenceCheckNamesTheFirstOffendingEntry) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const DivergenceCheck check(1e6);
  for (int n = 1; n <= kMaxStateSize; ++n) {
    StateVec x = StateVec::Constant(n, -3.0);
    EXPECT_EQ(check.index(x), -1) << n;
    x[n - 1] = 2e6;
    EXPECT_EQ(check.index(x), n - 1) << n;
    x[n / 2] = nan;
    EXPECT_EQ(check.index(x), n / 2) << n;
  }
  const DivergenceCheck unbounded(std::numeric_limits<double>::infinity());  // finite is all it asks
  EXPECT_EQ(unbounded.index(StateVec::Constant(7, 1e300)), -1);
  EXPECT_EQ(unbounded.index(StateVec::Constant(7, -std::numeric_limits<double>::infinity())), 0);
}

}  // namespace
}  // namespace usv
