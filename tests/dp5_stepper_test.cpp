// integrators/: the Stepper interface (integrators/integrator.hpp), DP5 dense
// output, the DP5 stepper guards, the integrator registry and the simulator with dp5
// (outputs from the dense output). Orders of accuracy: integrators_test.cpp.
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
