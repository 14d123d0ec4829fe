// integrators/: RK4 converges with order 4, Dormand-Prince 5(4) with order 5
// (propagated 5th-order solution), adaptive DP5 meets its tolerance, and the
// whole simulator gives the same paper run with dp5 and rk4.
#include <gtest/gtest.h>

#include <cmath>

#include "experiments/run/run.hpp"
#include "experiments/sim/simulation.hpp"
#include "integrators/integrator.hpp"
#include "integrators/dormand_prince.hpp"
#include "integrators/rk4.hpp"
#include "known_ode.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

using test::exact;
using test::kW;
using test::kY0;
using test::rhs;

double rk4_error(double T, int n) {
  const double h = T / n;
  StateVec x = exact(0), k1(3);
  Rk4Workspace<StateVec> ws(3);
  for (int i = 0; i < n; ++i) {
    rhs(i * h, x, k1);
    rk4_step(rhs, i * h, h, x, k1, ws);
  }
  return (x - exact(T)).cwiseAbs().maxCoeff();
}

// DP5 as a fixed-step method: tolerances so loose that every step is accepted.
double dp5_fixed_error(double T, int n) {
  const double h = T / n;
  Dp5Options o;
  o.rtol = 1e30;
  o.atol = 1e30;
  StateVec x = exact(0), k1(3);
  Dp5Workspace<StateVec> ws(3);
  for (int i = 0; i < n; ++i) {
    rhs(i * h, x, k1);
    double h_next = 0;
    const bool ok = dp5_step(rhs, i * h, h, x, k1, ws, o, h_next);
    EXPECT_TRUE(ok);
  }
  return (x - exact(T)).cwiseAbs().maxCoeff();
}

TEST(Rk4, GlobalErrorShowsOrderFourOnKnownSolution) {
  const double T = 10.0;
  double prev = rk4_error(T, 50);
  for (int n : {100, 200, 400}) {
    const double e = rk4_error(T, n);
    const double order = std::log2(prev / e);
    EXPECT_GT(order, 3.8) << "n=" << n << " err " << e;
    EXPECT_LT(order, 4.2) << "n=" << n << " err " << e;
    prev = e;
  }
  EXPECT_LT(prev, 2e-7);  // measured 1.1e-7 at h = 0.025
}

TEST(Dp5, FixedStepGlobalErrorShowsOrderFiveOnKnownSolution) {
  const double T = 10.0;
  double prev = dp5_fixed_error(T, 20);
  for (int n : {40, 80, 160}) {
    const double e = dp5_fixed_error(T, n);
    const double order = std::log2(prev / e);
    EXPECT_GT(order, 4.6) << "n=" << n << " err " << e;
    EXPECT_LT(order, 5.4) << "n=" << n << " err " << e;
    prev = e;
  }
  EXPECT_LT(prev, 2.5e-8);  // measured 1.2e-8 at h = 0.0625
}

TEST(Dp5, EmbeddedErrorEstimateShrinksLikeHToTheFifth) {
  // The error estimate is the 5th-4th difference: O(h^5) per step. With
  // rtol = 0, atol = 1 the normalised error is the RMS of the estimate itself.
  Dp5Options o;
  o.rtol = 0.0;
  o.atol = 1.0;
  o.safety = 1.0;
  o.fac_min = 1e-12;
  o.fac_max = 1e12;
  auto estimate = [&](double h) {
    StateVec x = exact(0.3), k1(3);
    Dp5Workspace<StateVec> ws(3);
    rhs(0.3, x, k1);
    double h_next = 0;
    dp5_step(rhs, 0.3, h, x, k1, ws, o, h_next);
    // h_next = h err^(-1/5) when unclamped, so err = (h / h_next)^5.
    return std::pow(h / h_next, 5.0);
  };
  const double e1 = estimate(0.2), e2 = estimate(0.1);
  const double order = std::log2(e1 / e2);
  EXPECT_GT(order, 4.6) << e1 << " " << e2;
  EXPECT_LT(order, 5.4) << e1 << " " << e2;
}

TEST(Dp5, RejectedStepLeavesStateUnchangedAndProposesSmallerStep) {
  Dp5Options o;
  o.rtol = 1e-14;
  o.atol = 1e-14;
  StateVec x = exact(0), k1(3);
  const StateVec x0 = x;
  Dp5Workspace<StateVec> ws(3);
  rhs(0, x, k1);
  double h_next = 0;
  EXPECT_FALSE(dp5_step(rhs, 0.0, 1.0, x, k1, ws, o, h_next));
  EXPECT_EQ(x, x0);
  EXPECT_LT(h_next, 1.0);
  EXPECT_GE(h_next, o.fac_min * 1.0);
}

// A plain adaptive driver around dp5_step (the one in simulation.cpp is bound
// to the closed loop).
struct AdaptiveResult {
  double max_abs_err = 0;
  long accepted = 0, rejected = 0;
};

AdaptiveResult adaptive(double T, double rtol, double atol) {
  Dp5Options o;
  o.rtol = rtol;
  o.atol = atol;
  StateVec x = exact(0), k1(3);
  Dp5Workspace<StateVec> ws(3);
  double t = 0, h = 1e-3;
  AdaptiveResult r;
  while (t < T) {
    const double h_try = std::min(h, T - t);
    rhs(t, x, k1);
    double h_next = h_try;
    if (dp5_step(rhs, t, h_try, x, k1, ws, o, h_next)) {
      t += h_try;
      ++r.accepted;
      r.max_abs_err = std::max(r.max_abs_err, (x - exact(t)).cwiseAbs().maxCoeff());
    } else {
      ++r.rejected;
    }
    h = h_next;
    EXPECT_GT(h, 1e-10);
    if (r.accepted + r.rejected > 1000000) break;
  }
  return r;
}

TEST(Dp5, AdaptiveWithRtol1e8MeetsToleranceOnKnownSolution) {
  // |y| <= ~1.7 here, so the per-step tolerance is ~1e-8 in absolute terms.
  // Error per step control bounds the local error; the global error over
  // 20 s (about 4 periods of the neutral oscillator) accumulates to a few
  // tolerances: measured 3.9e-8 (3.9 rtol) with 312 accepted, 22 rejected steps.
  const AdaptiveResult r = adaptive(20.0, 1e-8, 1e-10);
  EXPECT_LT(r.max_abs_err, 1e-7) << "accepted " << r.accepted << " rejected " << r.rejected;
  EXPECT_GT(r.accepted, 20);
  // Tolerance proportionality: 100x looser tolerance, ~100x larger error
  // (measured 4.2e-6 at rtol 1e-6), with fewer steps.
  const AdaptiveResult loose = adaptive(20.0, 1e-6, 1e-8);
  EXPECT_LT(loose.accepted, r.accepted);
  const double ratio = loose.max_abs_err / r.max_abs_err;
  EXPECT_GT(ratio, 30.0);
  EXPECT_LT(ratio, 300.0);
}

// Final recorded sample and every sample time of one run.
struct LastSample final : SampleSink {
  Sample last;
  std::vector<double> times;
  void on_sample(const Sample& s) override {
    last = s;
    times.push_back(s.t);
  }
};

TEST(SimulatorIntegrators, Dp5AndRk4AgreeOnPaperStraight) {
  const json base = test::paper_scenario("paper_straight");
  const Scenario rk = build_scenario(base);
  const Scenario dp = build_scenario(test::with(base, {"simulation.integrator=dp5", "simulation.rtol=1e-7",
                                                     "simulation.atol=1e-7"}));
  auto run = [](const Scenario& s, LastSample& last, RunMetrics& m) {
    MetricsAccumulator acc(s.metrics.settling_band, (1.0 - s.metrics.steady_fraction) * s.sim.t_final);
    SinkFanout both({&last, &acc});
    const RunStatus st = run_simulation(s, both);
    m = acc.result(st);
    return st;
  };
  LastSample a, b;
  RunMetrics ma, mb;
  const RunStatus sa = run(rk, a, ma);
  const RunStatus sb = run(dp, b, mb);
  ASSERT_FALSE(sa.diverged);
  ASSERT_FALSE(sb.diverged) << sb.diverged_reason;
  EXPECT_GT(sb.steps, 0);
  EXPECT_LT(sb.steps, sa.steps);  // adaptive: fewer (larger) steps than dt = 1e-3
  // Same output grid: dp5 lands exactly on every output instant.
  ASSERT_EQ(a.times.size(), b.times.size());
  for (std::size_t i = 0; i < a.times.size(); ++i) ASSERT_NEAR(a.times[i], b.times[i], 1e-9) << i;
  EXPECT_EQ(b.last.t, 100.0);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(a.last.x.eta[i], b.last.x.eta[i], 1e-4 * (1 + std::fabs(a.last.x.eta[i]))) << "eta " << i;
    EXPECT_NEAR(a.last.x.nu[i], b.last.x.nu[i], 1e-4 * (1 + std::fabs(a.last.x.nu[i]))) << "nu " << i;
  }
  using M = Metric;
  EXPECT_NEAR(ma[M::iae], mb[M::iae], 1e-4 * ma[M::iae]);
  EXPECT_NEAR(ma[M::ise], mb[M::ise], 1e-4 * ma[M::ise]);
  EXPECT_NEAR(ma[M::final_ep], mb[M::final_ep], 1e-3 * (1e-3 + ma[M::final_ep]));
  for (M k : {M::dist_rms_error_u, M::dist_rms_error_v, M::dist_rms_error_r}) EXPECT_NEAR(ma[k], mb[k], 1e-3 * ma[k]);
}

}  // namespace
}  // namespace usv
