// The derivative options of binn_ntsm (docs/mathematics.md section 3): the paper-literal BINN
// substitution alpha_u' := Xu', omega' := Xv' (eq. 30, 39, 42), the command
// filter converging to the exact derivatives as T_f -> 0, and the BINN start.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "controllers/virtual_law_controller.hpp"
#include "analysis/metrics.hpp"
#include "controllers/binn_ntsm.hpp"
#include "core/math.hpp"
#include "experiments/sim/closed_loop.hpp"
#include "experiments/sim/simulation.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

struct Collect final : SampleSink {
  std::vector<Sample> s;
  void on_sample(const Sample& x) override { s.push_back(x); }
};

std::vector<Sample> run(const std::vector<std::string>& sets) {
  const Scenario sc = build_scenario(test::with(test::paper_scenario("paper_straight"), sets));
  Collect c;
  run_simulation(sc, c);
  return c.s;
}

// A state near the paper_straight path (surge 0..10 m/s) at a time in [5, 15] s.
struct RandomPoint {
  VesselState x;
  double t;
};
RandomPoint random_point(std::mt19937_64& gen) {
  std::uniform_real_distribution<double> U(-1, 1);
  RandomPoint p;
  p.x.eta = {100 * U(gen), 20 * U(gen), U(gen)};
  p.x.nu = {5 + 5 * U(gen), 0.5 * U(gen), 0.05 * U(gen)};
  p.t = 10 + 5 * U(gen);
  return p;
}

TEST(BinnModes, SurgeLawDiffersFromExactOnlyByTheBinnSubstitution) {
  // tau_u(binn) - tau_u(exact) = m11 (Xu' - alpha_u') at the same state (eq. 31 vs eq. 28).
  const Scenario binn = build_scenario(test::paper_scenario("paper_straight"));
  const Scenario exact = build_scenario(test::with(test::paper_scenario("paper_straight"), {"controller.derivatives=exact"}));
  const auto* c = dynamic_cast<const BinnNtsm*>(binn.controller.get());
  const auto& P = c->params();
  auto gen = test::rng(21);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int k = 0; k < 50; ++k) {
    const RandomPoint pt = random_point(gen);
    const VesselState& x = pt.x;
    const double t = pt.t;
    const RefPoint ref = binn.reference->eval(t);
    DisturbanceEstimate est;
    est.tau_d_hat = {100 * U(gen), 10 * U(gen), 1000 * U(gen)};
    double xc[3] = {U(gen), 2 * U(gen), 7 * U(gen)}, d1[3], d2[3];
    ControlDiagnostics g1, g2;
    const Vec3 tb = binn.controller->compute(t, x, ref, est, xc, d1, g1);
    const Vec3 te = exact.controller->compute(t, x, ref, est, xc, d2, g2);
    const VirtualLaw w = virtual_law(virtual_law_of(*c)->virtual_law_gains(), x, ref);
    const double Xu_dot = shunting_rate(P.A1, P.B1, P.D1, xc[1], w.alpha_u);
    EXPECT_NEAR(tb[0] - te[0], binn.nominal.m11 * (Xu_dot - w.alpha_u_dot), 1e-6 * (1 + std::fabs(tb[0])));
    EXPECT_DOUBLE_EQ(d1[1], Xu_dot);  // the BINN state integrates eq. 29
    EXPECT_DOUBLE_EQ(d1[2], shunting_rate(P.A2, P.B2, P.D2, xc[2], w.omega));  // eq. 39 with input omega
    EXPECT_DOUBLE_EQ(g1[kChS1], g2[kChS1]);
  }
}

TEST(BinnModes, ExponentPairsWhoseProductsOverflowIntAreNotTakenForFiveThirds) {
  // Integers may reach 1e9 in magnitude, so 3p and 5q (the 5/3 fast-path test)
  // overflow int: undefined behaviour, found by fuzz_override, that the
  // -fsanitize=undefined build of this test catches. p = 999999999 and
  // q = 199999999 are odd with p/q = 5 + 4/q, so the law must agree with
  // p/q = 5/1 up to the 2e-8 exponent difference and be far from 5/3.
  const std::string big_p = "999999999", big_q = "199999999";
  const auto build = [](const std::string& p, const std::string& q) {
    return build_scenario(test::with(test::paper_scenario("paper_straight"),
                                     {"controller.derivatives=exact", "controller.p1=" + p, "controller.q1=" + q,
                                      "controller.p2=" + p, "controller.q2=" + q}));
  };
  const Scenario big = build(big_p, big_q), five = build("5", "1"), five_thirds = build("5", "3");
  auto gen = test::rng(23);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int k = 0; k < 50; ++k) {
    const RandomPoint pt = random_point(gen);
    const VesselState& x = pt.x;
    const double t = pt.t;
    const RefPoint ref = big.reference->eval(t);
    DisturbanceEstimate est;
    double xc[3] = {U(gen), 0, 0}, d[3];
    ControlDiagnostics g;
    const Vec3 tb = big.controller->compute(t, x, ref, est, xc, d, g);
    const Vec3 t5 = five.controller->compute(t, x, ref, est, xc, d, g);
    const Vec3 t53 = five_thirds.controller->compute(t, x, ref, est, xc, d, g);
    for (int i : {0, 2}) {
      ASSERT_TRUE(std::isfinite(t5[i]));
      EXPECT_NEAR(tb[i], t5[i], 1e-6 * (1 + std::fabs(t5[i]))) << "channel " << i << " sample " << k;
      EXPECT_GT(std::fabs(t5[i] - t53[i]), 1e-3 * (1 + std::fabs(t5[i]))) << "channel " << i << " sample " << k;
    }
  }
}

TEST(BinnModes, ASurfaceThatOverflowsIsADivergenceEvenWhileSatKeepsTheCommandFinite) {
  // p1/q1 = 999999999: |ue|^(p1/q1) is inf for |ue| > 1 at the start (u = 0,
  // alpha_u of a few m/s), so s1 = -inf; sat(s1) = -1 and |ue|^(2 - p1/q1) = 0
  // keep tau_u finite. The run was reported as converged with s1 = -inf in
  // every row (hostile tester); it must stop at t = 0 naming the surface.
  const Scenario sc = build_scenario(
      test::with(test::paper_scenario("paper_straight"), {"controller.p1=999999999", "controller.q1=1"}));
  SampleSink none;
  const RunStatus st = run_simulation(sc, none);
  EXPECT_TRUE(st.diverged);
  EXPECT_EQ(st.diverged_time, 0.0);
  EXPECT_EQ(st.diverged_reason, "sliding surface s1 or s2 is not finite");
  // The paper's exponents on the same scenario run to the end.
  const RunStatus ok = run_simulation(build_scenario(test::with(test::paper_scenario("paper_straight"),
                                                                {"simulation.t_final=1"})),
                                      none);
  EXPECT_FALSE(ok.diverged) << ok.diverged_reason;
}

TEST(BinnModes, CommandFilterConvergesToExactDerivativesAsTfShrinks) {
  const auto exact = run({"controller.derivatives=exact", "simulation.t_final=20"});
  double prev = INFINITY;
  for (double tf : {0.2, 0.1, 0.05, 0.025}) {
    const auto f = run({"controller.derivatives=filtered", "controller.T_f=" + std::to_string(tf), "simulation.t_final=20"});
    ASSERT_EQ(f.size(), exact.size());
    double err = 0;
    for (std::size_t i = 0; i < f.size(); ++i)
      err = std::max(err, std::hypot(f[i].x.eta[0] - exact[i].x.eta[0], f[i].x.eta[1] - exact[i].x.eta[1]));
    EXPECT_LT(err, prev) << "T_f = " << tf;
    prev = err;
  }
  // The ground is the monotone convergence to the exact run as T_f shrinks
  // (the limit T_f -> 0 is the exact derivative); this absolute bound is a regression value.
  EXPECT_LT(prev, 0.5);  // metres, at T_f = 0.025 s
}

TEST(BinnModes, SteadyStartPutsTheNeuronsAtTheSteadyStateOfTheInitialInput) {
  const Scenario sc = build_scenario(test::with(test::paper_scenario("paper_straight"), {"controller.binn_init=steady"}));
  const auto* c = dynamic_cast<const BinnNtsm*>(sc.controller.get());
  const auto& P = c->params();
  ClosedLoop loop(sc);
  const StateVec x = loop.initial_state();
  const VirtualLaw w = virtual_law(virtual_law_of(*c)->virtual_law_gains(), vessel_state(x), sc.reference->eval(0));
  EXPECT_DOUBLE_EQ(x[7], shunting_steady_state(P.A1, P.B1, P.D1, w.alpha_u));
  EXPECT_DOUBLE_EQ(x[8], shunting_steady_state(P.A2, P.B2, P.D2, w.omega));
  EXPECT_NEAR(shunting_rate(P.A1, P.B1, P.D1, x[7], w.alpha_u), 0.0, 1e-12);
  const Scenario zero = build_scenario(test::paper_scenario("paper_straight"));
  const StateVec x0 = ClosedLoop(zero).initial_state();
  EXPECT_EQ(x0[6], 0.0);
  EXPECT_EQ(x0[7], 0.0);
  EXPECT_EQ(x0[8], 0.0);
}

// The boundary layer by the reciprocal of sat_delta (a multiplication, not a division):
// fl(x fl(1/d)) is within (2u + u^2)|x/d| of x/d and fl(x/d) within u|x/d|,
// so the two differ by at most 3u|x/d| <= 3u(1 + u)|q| (u = 2^-53); for a subnormal sat_delta, whose
// reciprocal is infinite, the quotient itself. Ground: sat(s1) at s1 = 0
// (xi = 0, ue = 0 exactly: u set to alpha_u, which does not depend on u) is
// 0, so tau_u is finite; 0 times an infinite reciprocal would be NaN.
TEST(BinnModes, BoundaryLayerIsTheQuotientWithinAnUlpAndExactForASubnormalDelta) {
  std::mt19937_64 gen(5);
  std::uniform_real_distribution<double> U(-3, 3);
  for (double delta : {0.1, 0.3, 1.0, 7e-3, 1e-300}) {
    for (int k = 0; k < 2000; ++k) {
      const double x = U(gen) * delta;
      const double q = sat(x, delta), r = sat_reciprocal(x, 1.0 / delta);
      constexpr double u = 0x1p-53;
      ASSERT_LE(std::fabs(q - r), 3 * u * (1 + u) * std::fabs(q)) << "x=" << x << " delta=" << delta;
    }
  }
  // BoundaryLayer: the reciprocal form where 1/delta is finite, the quotient where not.
  EXPECT_EQ(BoundaryLayer(0.1)(0.037), sat_reciprocal(0.037, 1.0 / 0.1));
  EXPECT_EQ(BoundaryLayer(4.9e-324)(0.0), 0.0);
  EXPECT_EQ(BoundaryLayer(4.9e-324)(-1e-320), -1.0);
  const Scenario sc = build_scenario(test::with(test::paper_scenario("paper_straight"), {"controller.sat_delta=4.9e-324"}));
  const auto* c = dynamic_cast<const BinnNtsm*>(sc.controller.get());
  ASSERT_NE(c, nullptr);
  VesselState x;
  x.eta = {3.0, -2.0, 0.2};
  const RefPoint ref = sc.reference->eval(5.0);
  x.nu = {virtual_law(virtual_law_of(*c)->virtual_law_gains(), x, ref).alpha_u, 0.1, 0.01};
  const DisturbanceEstimate est;
  double xc[3] = {0.0, 0.5, 0.2}, xc_dot[3];
  ControlDiagnostics d;
  const Vec3 tau = c->compute(5.0, x, ref, est, xc, xc_dot, d);
  ASSERT_EQ(d[kChUe], 0.0);
  ASSERT_EQ(d[kChS1], 0.0);
  EXPECT_TRUE(std::isfinite(tau[0])) << tau[0];
  EXPECT_TRUE(std::isfinite(c->compute_stage(5.0, x, ref, est, xc, xc_dot)[0]));
}

}  // namespace
}  // namespace usv
