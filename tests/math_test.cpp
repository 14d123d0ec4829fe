// core/math.hpp: sig^a, abs_pow, sat (eq. 32), fal (eq. 18) and the BINN
// shunting neuron (eq. 7), including its invariance of [-D, B] and its steady state.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/math.hpp"
#include "integrators/rk4.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

TEST(Sig, IsOddWithCorrectValuesAndNeverNaNForNegativeBase) {
  for (double a : {1.0 / 3, 0.5, 5.0 / 3, 2.0 - 5.0 / 3, 2.0, 3.0}) {
    for (double x : {1e-9, 0.01, 0.3, 1.0, 2.5, 1e4}) {
      const double expected = std::pow(x, a);
      EXPECT_DOUBLE_EQ(sig(x, a), expected) << "x=" << x << " a=" << a;
      EXPECT_DOUBLE_EQ(sig(-x, a), -expected) << "x=" << -x << " a=" << a;  // std::pow(-x, a) would be NaN
      EXPECT_FALSE(std::isnan(sig(-x, a)));
    }
    EXPECT_EQ(sig(0.0, a), 0.0);
    EXPECT_EQ(sig(-0.0, a), 0.0);
  }
  EXPECT_DOUBLE_EQ(sig(-8.0, 1.0 / 3), -2.0);
  EXPECT_DOUBLE_EQ(sig(-2.0, 1.0), -2.0);
}

TEST(AbsPow, IsEvenNonNegativeAndZeroAtZeroForPositiveExponent) {
  for (double a : {2.0 / 3, 1.0, 1.5}) {
    for (double x : {0.01, 0.5, 3.0}) {
      EXPECT_DOUBLE_EQ(abs_pow(x, a), std::pow(x, a));
      EXPECT_DOUBLE_EQ(abs_pow(-x, a), std::pow(x, a));
      EXPECT_GE(abs_pow(-x, a), 0.0);
    }
    EXPECT_EQ(abs_pow(0.0, a), 0.0);
  }
  EXPECT_EQ(abs_pow(0.0, 0.0), 1.0);  // x^0 = 1
  EXPECT_DOUBLE_EQ(abs_pow(-4.0, 0.5), 2.0);
}

TEST(Sat, IsLinearInsideTheLayerAndClampsToPlusMinusOneOutside) {
  const double d = 0.1;
  EXPECT_EQ(sat(0.0, d), 0.0);
  EXPECT_DOUBLE_EQ(sat(0.05, d), 0.5);
  EXPECT_DOUBLE_EQ(sat(-0.05, d), -0.5);
  EXPECT_DOUBLE_EQ(sat(0.1, d), 1.0);
  EXPECT_DOUBLE_EQ(sat(-0.1, d), -1.0);
  EXPECT_EQ(sat(0.2, d), 1.0);
  EXPECT_EQ(sat(-0.2, d), -1.0);
  EXPECT_EQ(sat(1e300, d), 1.0);
  EXPECT_EQ(sat(-1e300, d), -1.0);
  auto g = test::rng(1);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int i = 0; i < 1000; ++i) {
    const double x = U(g);
    EXPECT_EQ(sat(-x, d), -sat(x, d));
    EXPECT_LE(std::fabs(sat(x, d)), 1.0);
  }
}

TEST(Fal, MatchesSigOutsideDeltaAndIsLinearInside) {
  const double delta = 0.01;
  for (double a : {0.1, 0.2, 0.3, 0.5}) {
    // Outside: sig^a(e).
    for (double e : {0.0100001, 0.02, 0.5, 3.0, 100.0}) {
      EXPECT_DOUBLE_EQ(fal(e, a, delta), std::pow(e, a));
      EXPECT_DOUBLE_EQ(fal(-e, a, delta), -std::pow(e, a));
    }
    // Inside: e / delta^(1-a), a straight line through 0.
    const double slope = 1.0 / std::pow(delta, 1.0 - a);
    for (double e : {0.0, 1e-6, 0.003, 0.0099}) {
      EXPECT_DOUBLE_EQ(fal(e, a, delta), e * slope) << "a=" << a << " e=" << e;
      EXPECT_DOUBLE_EQ(fal(-e, a, delta), -e * slope);
    }
    EXPECT_EQ(fal(0.0, a, delta), 0.0);
    // Linearity inside: fal(2e) = 2 fal(e).
    EXPECT_DOUBLE_EQ(fal(0.004, a, delta), 2 * fal(0.002, a, delta));
  }
}

TEST(Fal, IsContinuousAtAbsEEqualsDelta) {
  for (double delta : {0.01, 0.1, 1.0, 2.0}) {
    for (double a : {0.1, 0.3, 0.5, 0.9}) {
      const double at = std::pow(delta, a);
      const double below = fal(std::nextafter(delta, 0.0), a, delta);
      const double above = fal(std::nextafter(delta, 10.0), a, delta);
      EXPECT_NEAR(fal(delta, a, delta), at, 1e-14 * at);
      EXPECT_NEAR(below, at, 1e-12 * at) << "delta=" << delta << " a=" << a;
      EXPECT_NEAR(above, at, 1e-12 * at) << "delta=" << delta << " a=" << a;
      EXPECT_NEAR(fal(-std::nextafter(delta, 0.0), a, delta), -at, 1e-12 * at);
      EXPECT_NEAR(fal(-std::nextafter(delta, 10.0), a, delta), -at, 1e-12 * at);
    }
  }
}

TEST(Fal, IsOddAndMonotoneOnRandomInputs) {
  auto g = test::rng(2);
  std::uniform_real_distribution<double> U(-0.1, 0.1);
  for (int i = 0; i < 2000; ++i) {
    const double e = U(g), e2 = e + std::fabs(U(g)) + 1e-9;
    EXPECT_EQ(fal(-e, 0.3, 0.01), -fal(e, 0.3, 0.01));
    EXPECT_LT(fal(e, 0.3, 0.01), fal(e2, 0.3, 0.01));
  }
}

TEST(ShuntingNeuron, RateMatchesEq7ForPositiveNegativeAndZeroInput) {
  const double A = 10, B = 2, D = 3, X = 0.4;
  EXPECT_DOUBLE_EQ(shunting_rate(A, B, D, X, 5.0), -A * X + (B - X) * 5.0);
  EXPECT_DOUBLE_EQ(shunting_rate(A, B, D, X, -5.0), -A * X - (D + X) * 5.0);
  EXPECT_DOUBLE_EQ(shunting_rate(A, B, D, X, 0.0), -A * X);
}

TEST(ShuntingNeuron, VectorFieldPointsInwardOnTheBoundsForAnyInput) {
  // The invariance argument for [-D, B]: X' <= 0 at X = B and X' >= 0 at X = -D.
  const double A = 4, B = 7, D = 5;
  for (double in : {-1e9, -1e3, -1.0, 0.0, 1.0, 1e3, 1e9}) {
    EXPECT_LE(shunting_rate(A, B, D, B, in), 0.0) << in;
    EXPECT_GE(shunting_rate(A, B, D, -D, in), 0.0) << in;
  }
}

TEST(ShuntingNeuron, StaysWithinMinusDAndBUnderRandomBoundedAndHugeInputs) {
  struct Gains { double A, B, D; };
  const Gains gains[] = {{10, 2, 2}, {4, 7, 7}, {9, 4, 4}, {10, 10, 10}, {1, 0.5, 3}};
  auto g = test::rng(3);
  std::uniform_real_distribution<double> U(-1, 1);
  std::uniform_real_distribution<double> Lg(-3, 6);  // |in| in [1e-3, 1e6]
  int steps_total = 0;
  for (const auto& k : gains) {
    for (int run = 0; run < 20; ++run) {
      const double in_max = std::pow(10.0, Lg(g));
      // dt (A + |in|) < 1 keeps RK4's stability polynomial in (0, 1].
      const double dt = 0.5 / (k.A + in_max);
      double in = 0;
      auto f = [&](double, const StateVec& y, StateVec& dy) { dy[0] = shunting_rate(k.A, k.B, k.D, y[0], in); };
      StateVec x(1), k1(1);
      x[0] = -k.D + (k.B + k.D) * 0.5 * (1 + U(g));  // X0 in [-D, B]
      if (run == 0) x[0] = k.B;
      if (run == 1) x[0] = -k.D;
      Rk4Workspace<StateVec> ws(1);
      for (int n = 0; n < 500; ++n) {
        in = in_max * U(g);  // held over the step
        if (n % 50 < 5) in = (n % 2 ? 1 : -1) * in_max;  // bursts at the extreme
        f(n * dt, x, k1);
        rk4_step(f, n * dt, dt, x, k1, ws);
        ASSERT_GE(x[0], -k.D) << "A=" << k.A << " in_max=" << in_max << " step " << n;
        ASSERT_LE(x[0], k.B) << "A=" << k.A << " in_max=" << in_max << " step " << n;
        ++steps_total;
      }
    }
  }
  EXPECT_EQ(steps_total, 5 * 20 * 500);
}

TEST(ShuntingNeuron, SteadyStateFormulaMatchesLongIntegration) {
  struct Case { double A, B, D, in; };
  const Case cases[] = {{10, 2, 2, 3.7}, {10, 2, 2, -11.0}, {4, 7, 7, 0.25}, {4, 7, 7, -0.6},
                        {9, 4, 4, 1e3}, {10, 10, 10, 0.0}, {1, 0.5, 3, -2.0}};
  for (const auto& c : cases) {
    const double rate = c.A + std::fabs(c.in);
    const double dt = 0.2 / rate;
    const int n = static_cast<int>(60.0 / (rate * dt));  // 60 time constants
    auto f = [&](double, const StateVec& y, StateVec& dy) { dy[0] = shunting_rate(c.A, c.B, c.D, y[0], c.in); };
    StateVec x(1), k1(1);
    x[0] = 0.0;
    Rk4Workspace<StateVec> ws(1);
    for (int i = 0; i < n; ++i) {
      f(i * dt, x, k1);
      rk4_step(f, i * dt, dt, x, k1, ws);
    }
    const double ss = shunting_steady_state(c.A, c.B, c.D, c.in);
    EXPECT_NEAR(x[0], ss, 1e-12 * std::max(1.0, std::fabs(ss))) << "A=" << c.A << " in=" << c.in;
    EXPECT_NEAR(shunting_rate(c.A, c.B, c.D, ss, c.in), 0.0, 1e-12 * rate);
    // The paper's point (docs/mathematics.md section 3): X_ss = B in / (A + in) is not in.
    if (c.in > 0) {
      EXPECT_DOUBLE_EQ(ss, c.B * c.in / (c.A + c.in));
    }
  }
}

TEST(IsOddPositive, AcceptsOnlyPositiveOddIntegers) {
  EXPECT_TRUE(is_odd_positive(1));
  EXPECT_TRUE(is_odd_positive(3));
  EXPECT_TRUE(is_odd_positive(5));
  EXPECT_FALSE(is_odd_positive(0));
  EXPECT_FALSE(is_odd_positive(4));
  EXPECT_FALSE(is_odd_positive(-3));
  EXPECT_FALSE(is_odd_positive(-1));
}

}  // namespace
}  // namespace usv
