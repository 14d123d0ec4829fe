// rk4_step_to's vector updates (one loop for every length, integrators/rk4.hpp)
// against the step written as Eigen expressions, bit for bit, for every
// closed-loop length up to kMaxStateSize, in place and into another vector;
// Rk4Stepper's steps (virtual, and on the system's final type) likewise over
// a grid.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "float_bits.hpp"
#include "integrators/rk4.hpp"

namespace usv {
namespace {

using test::same_bits;

// A nonlinear, state-coupled right-hand side, so that every stage matters.
void test_rhs(double t, const StateVec& y, StateVec& dy) {
  dy.resize(y.size());
  for (int i = 0; i < y.size(); ++i) dy[i] = std::sin(t + y[i]) - 0.3 * y[(i + 1) % y.size()] * y[i];
}

// The classic RK4 step as Eigen expressions: the independent ground.
StateVec eigen_rk4_step(double t, double h, double t_end, const StateVec& x, const StateVec& k1) {
  const int n = static_cast<int>(x.size());
  StateVec k2(n), k3(n), k4(n), tmp(n);
  tmp = x + (0.5 * h) * k1;
  test_rhs(t + 0.5 * h, tmp, k2);
  tmp = x + (0.5 * h) * k2;
  test_rhs(t + 0.5 * h, tmp, k3);
  tmp = x + h * k3;
  test_rhs(t_end, tmp, k4);
  return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

TEST(Rk4Step, EveryLengthEqualsTheEigenExpressionStepBitForBit) {
  std::mt19937_64 g(7);
  std::uniform_real_distribution<double> u(-3, 3);
  for (int n = 1; n <= kMaxStateSize; ++n) {
    for (int trial = 0; trial < 40; ++trial) {
      StateVec x(n), k1(n), out(n);
      for (int i = 0; i < n; ++i) x[i] = u(g);
      const double t = trial * 1e-3, h = 1e-3 * (1 + trial % 7);
      test_rhs(t, x, k1);
      const StateVec plain = eigen_rk4_step(t, h, t + h, x, k1);
      Rk4Workspace<StateVec> w(n);
      rk4_step_to(test_rhs, t, h, t + h, x, k1, w, out);
      for (int i = 0; i < n; ++i) ASSERT_TRUE(same_bits(out[i], plain[i])) << "n=" << n << " entry " << i;
      StateVec y = x;  // in place (out is x itself)
      rk4_step(test_rhs, t, h, y, k1, w);
      for (int i = 0; i < n; ++i) ASSERT_TRUE(same_bits(y[i], plain[i])) << "n=" << n << " in place, entry " << i;
    }
  }
}

// test_rhs as an OdeSystem, final (as the run loop's ContinuousModel is).
class TestSystem final : public OdeSystem {
 public:
  void derivative(double t, const StateVec& x, StateVec& dx) const override { test_rhs(t, x, dx); }
};

TEST(Rk4Step, StepperOnTheFinalSystemTypeEqualsEigenStepsOnItsGridBitForBit) {
  // Through step() (virtual calls) and step_on() (the system's final type),
  // from node to node of the grid t_n = n dt.
  std::mt19937_64 g(9);
  std::uniform_real_distribution<double> u(-3, 3);
  const TestSystem sys;
  for (int n : {1, 6, 7, 9, 15, 16, 17, 18, 25, kMaxStateSize}) {
    for (bool direct : {false, true}) {
      IntegratorSettings set;
      set.dt = 1e-3;
      set.t_final = 0.05;
      Rk4Stepper stepper(set);
      StateVec x(n);
      for (int i = 0; i < n; ++i) x[i] = u(g);
      stepper.initialise(sys, 0.0, x);
      StateVec f(n), y = x;
      for (long k = 0; !stepper.finished(); ++k) {
        sys.derivative(stepper.t(), stepper.x(), f);
        const double t1 = direct ? stepper.step_on(sys, f).t1 : stepper.step(f).t1;
        y = eigen_rk4_step(k * set.dt, set.dt, (k + 1) * set.dt, y, f);
        ASSERT_TRUE(same_bits(t1, (k + 1) * set.dt)) << "n=" << n << " step " << k;
        for (int i = 0; i < n; ++i)
          ASSERT_TRUE(same_bits(stepper.x()[i], y[i])) << "n=" << n << " step " << k << " entry " << i;
      }
    }
  }
}

}  // namespace
}  // namespace usv
