// integrators/: RK4 converges with order 4, Dormand-Prince 5(4) with order 5
// (propagated 5th-order solution), adaptive DP5 meets its tolerance, and the
// whole simulator gives the same paper run with dp5 and rk4.
#include <gtest/gtest.h>

#include <cmath>

#include "experiments/run.hpp"
#include "experiments/simulation.hpp"
#include "integrators/integrator.hpp"
#include "integrators/dormand_prince.hpp"
#include "integrators/rk4.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

// Problem 1: y' = -y + sin t, y(0) = y0; y = (y0 + 1/2) e^-t + (sin t - cos t) / 2.
// Problem 2: the harmonic oscillator x' = w y, y' = -w x (2-D, rotation).
// Stacked into one 3-D non-autonomous system so that the stage times matter.
constexpr double kW = 1.3, kY0 = 2.0;

void rhs(double t, const StateVec& x, StateVec& dx) {
  dx[0] = -x[0] + std::sin(t);
  dx[1] = kW * x[2];
  dx[2] = -kW * x[1];
}

StateVec exact(double t) {
  StateVec x(3);
  x[0] = (kY0 + 0.5) * std::exp(-t) + 0.5 * (std::sin(t) - std::cos(t));
  x[1] = std::cos(kW * t);
  x[2] = -std::sin(kW * t);
  return x;
}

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

namespace usv {
namespace {

// ---------------------------------------------------------------------------
// The Stepper interface (integrators/integrator.hpp) and DP5 dense output.

struct KnownProblem final : OdeSystem {
  void derivative(double t, const StateVec& x, StateVec& dx) const override {
    dx.resize(3);
    rhs(t, x, dx);
  }
};

struct DenseRun {
  double node_err = 0, dense_err = 0, longest_step = 0;
  long steps = 0;
};

// Runs the known problem through a Dp5Stepper, probing the dense output at nine
// interior points of every step.
DenseRun dense_run(IntegratorSettings s) {
  KnownProblem f;
  auto st = integrator_registry().create(json{{"type", "dp5"}}, "simulation", s, "rk4");
  st->initialise(f, 0.0, exact(0));
  StateVec f0(3), xo(3);
  DenseRun r;
  while (!st->finished()) {
    f.derivative(st->t(), st->x(), f0);
    const StepResult res = st->step(f0);
    EXPECT_TRUE(res.ok) << res.error;
    if (!res.ok) break;
    ++r.steps;
    r.longest_step = std::max(r.longest_step, res.t1 - res.t0);
    r.node_err = std::max(r.node_err, (st->x() - exact(res.t1)).cwiseAbs().maxCoeff());
    for (int i = 1; i <= 9; ++i) {
      const double t = res.t0 + 0.1 * i * (res.t1 - res.t0);
      EXPECT_EQ(st->dense_output(t, xo), t);
      r.dense_err = std::max(r.dense_err, (xo - exact(t)).cwiseAbs().maxCoeff());
    }
  }
  return r;
}

TEST(Dp5DenseOutput, InterpolantMeetsTheStepToleranceBetweenNodes) {
  IntegratorSettings s;
  s.t_final = 20.0;
  s.dt = 1e-3;
  s.rtol = 1e-8;
  s.atol = 1e-10;
  s.max_step = 10.0;
  const DenseRun r = dense_run(s);
  // Same bound as the nodes' (3.9e-8 measured there): the 4th-order extension
  // adds no more than the step tolerance.
  EXPECT_LT(r.node_err, 1e-7);
  EXPECT_LT(r.dense_err, 1e-7) << "node error " << r.node_err;
  std::printf("dp5 rtol 1e-8: %ld steps, node error %.3g, dense-output error %.3g\n", r.steps, r.node_err,
              r.dense_err);
}

TEST(Dp5DenseOutput, InterpolantConvergesAtLeastAtFourthOrderWithFixedSteps) {
  // Loose tolerances: every step accepted at max_step, so h is fixed.
  auto err = [](double h) {
    IntegratorSettings s;
    s.t_final = 8.0;
    s.dt = h;
    s.max_step = h;
    s.rtol = 1e-2;  // the error estimate stays below 1 at these h
    s.atol = 1e-2;
    return dense_run(s).dense_err;
  };
  const double e1 = err(0.2), e2 = err(0.1);
  EXPECT_GT(std::log2(e1 / e2), 3.8) << e1 << " " << e2;
}

TEST(Dp5Stepper, HonoursMaxStep) {
  IntegratorSettings s;
  s.t_final = 10.0;
  s.dt = 1e-3;
  s.rtol = 1e-3;
  s.atol = 1e-3;
  s.max_step = 0.05;
  const DenseRun r = dense_run(s);
  EXPECT_LE(r.longest_step, 0.05 + 1e-15);
  EXPECT_GE(r.steps, 200);
}

// y' = y^2, y(0) = 1 blows up at t = 1: the step size collapses.
struct BlowUp final : OdeSystem {
  void derivative(double, const StateVec& x, StateVec& dx) const override {
    dx.resize(1);
    dx[0] = x[0] * x[0];
  }
};

TEST(Dp5Stepper, StepSizeCollapseStopsWithAClearErrorInsteadOfHanging) {
  IntegratorSettings s;
  s.t_final = 2.0;
  BlowUp f;
  Dp5Stepper st(s);
  StateVec x0(1);
  x0[0] = 1.0;
  st.initialise(f, 0.0, x0);
  StateVec f0(1);
  StepResult r;
  for (long i = 0; i < 1000000 && r.ok && !st.finished(); ++i) {
    f.derivative(st.t(), st.x(), f0);
    r = st.step(f0);
  }
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("underflow"), std::string::npos) << r.error;
  EXPECT_NEAR(st.t(), 1.0, 1e-2);  // near the blow-up (the numerical one, not exactly 1)
}

TEST(Dp5Stepper, AttemptLimitStopsWithAClearError) {
  IntegratorSettings s;
  s.t_final = 1e6;
  s.max_step = 1e-3;
  s.max_attempts = 50;
  KnownProblem f;
  Dp5Stepper st(s);
  st.initialise(f, 0.0, exact(0));
  StateVec f0(3);
  StepResult r;
  long n = 0;
  while (r.ok && n < 1000) {
    f.derivative(st.t(), st.x(), f0);
    r = st.step(f0);
    ++n;
  }
  ASSERT_FALSE(r.ok);
  EXPECT_EQ(n, 51);
  EXPECT_NE(r.error.find("step attempts"), std::string::npos) << r.error;
}

TEST(IntegratorRegistry, ListsRk4AndDp5AndRejectsTinyRtol) {
  EXPECT_TRUE(integrator_registry().contains("rk4"));
  EXPECT_TRUE(integrator_registry().contains("dp5"));
  const json base = test::paper_scenario("paper_straight");
  for (const char* set : {"simulation.rtol=1e-300", "simulation.rtol=1e-15"}) {
    try {
      build_scenario(test::with(base, {"simulation.integrator=dp5", set}));
      ADD_FAILURE() << set << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("simulation.rtol"), std::string::npos) << e.what();
    }
  }
  EXPECT_NO_THROW(build_scenario(test::with(base, {"simulation.integrator=dp5", "simulation.rtol=1e-13"})));
}

// ---------------------------------------------------------------------------
// The simulator with dp5: outputs from the dense output.

struct Outputs final : SampleSink {
  std::vector<Sample> s;
  void on_sample(const Sample& x) override { s.push_back(x); }
};

RunStatus run_dp5(const std::vector<std::string>& sets, Outputs* out = nullptr) {
  json j = test::with(test::paper_scenario("paper_straight"), sets);
  j["simulation"]["t_final"] = 20.0;
  j["simulation"]["integrator"] = "dp5";
  const Scenario sc = build_scenario(j);
  Outputs local;
  const RunStatus st = run_simulation(sc, out ? *out : local);
  EXPECT_FALSE(st.diverged) << st.diverged_reason;
  return st;
}

TEST(SimulatorDp5, StepCountDoesNotDependOnOutputInterval) {
  for (const char* tol : {"1e-6", "1e-4"}) {
    const std::string rtol = std::string("simulation.rtol=") + tol, atol = std::string("simulation.atol=") + tol;
    const RunStatus a = run_dp5({rtol, atol, "simulation.output_interval=0.01"});
    const RunStatus b = run_dp5({rtol, atol, "simulation.output_interval=0.001"});
    const RunStatus c = run_dp5({rtol, atol, "simulation.output_interval=0.5"});
    EXPECT_EQ(a.steps, b.steps) << tol;
    EXPECT_EQ(a.steps, c.steps) << tol;
    EXPECT_EQ(a.rejected_steps, b.rejected_steps) << tol;
    EXPECT_EQ(a.rejected_steps, c.rejected_steps) << tol;
    EXPECT_EQ(a.samples, 2001) << tol;
    EXPECT_EQ(b.samples, 20001) << tol;
    EXPECT_EQ(c.samples, 41) << tol;
    std::printf("dp5 paper_straight 20 s, rtol = atol = %s: %ld accepted, %ld rejected steps\n", tol, a.steps,
                a.rejected_steps);
    // At 1e-4 the tolerance allows steps near max_step = 0.1 s: landing on
    // every 0.01 s output took 2002 steps (measured before dense output).
    if (std::string(tol) == "1e-4") {
      EXPECT_LT(a.steps, 400);
    }
  }
}

TEST(SimulatorDp5, MaxStepIsHonoured) {
  const RunStatus a = run_dp5({"simulation.rtol=1e-4", "simulation.atol=1e-4", "simulation.max_step=0.02"});
  EXPECT_GE(a.steps, 1000);
}

TEST(SimulatorDp5, DenseOutputsMatchAFineRk4RunAtEveryOutputInstant) {
  Outputs dp;
  run_dp5({"simulation.rtol=1e-9", "simulation.atol=1e-9", "simulation.output_interval=0.05"}, &dp);
  json j = test::paper_scenario("paper_straight");
  j["simulation"]["t_final"] = 20.0;
  j["simulation"]["dt"] = 2.5e-4;
  j["simulation"]["output_interval"] = 0.05;
  Outputs rk;
  const RunStatus st = run_simulation(build_scenario(j), rk);
  ASSERT_FALSE(st.diverged);
  ASSERT_EQ(dp.s.size(), rk.s.size());
  double worst = 0;
  for (std::size_t i = 0; i < dp.s.size(); ++i) {
    ASSERT_NEAR(dp.s[i].t, rk.s[i].t, 1e-9);
    worst = std::max(worst, (dp.s[i].x.eta.head<2>() - rk.s[i].x.eta.head<2>()).norm());
    worst = std::max(worst, (dp.s[i].x.nu - rk.s[i].x.nu).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-4);
  std::printf("dp5 (rtol 1e-9) dense outputs vs rk4 dt 2.5e-4: largest deviation %.3g\n", worst);
}

}  // namespace
}  // namespace usv
