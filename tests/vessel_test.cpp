// plants/vessel.hpp: eq. 3 component by component, passivity of the unforced
// plant, the actuator limits of docs/mathematics.md section 1 and the model_error section.
#include <gtest/gtest.h>

#include <cmath>

#include "experiments/sim/closed_loop.hpp"
#include "experiments/sim/simulation.hpp"
#include "integrators/rk4.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

TEST(Vessel, DefaultParametersAreTable1OfThePaper) {
  const VesselParams p;
  EXPECT_EQ(p.m11, 1.2e5);
  EXPECT_EQ(p.m22, 1.779e5);
  EXPECT_EQ(p.m33, 6.36e7);
  EXPECT_EQ(p.d11, 2.15e4);
  EXPECT_EQ(p.d22, 1.47e5);
  EXPECT_EQ(p.d33, 8.02e6);
  EXPECT_FALSE(p.tau_u_max.has_value());
  EXPECT_FALSE(p.tau_r_max.has_value());
}

TEST(Vessel, DerivativeMatchesEq3ComponentByComponentAtRandomStates) {
  VesselParams p;
  p.m11 = 1.3e5; p.m22 = 1.9e5; p.m33 = 5e7; p.d11 = 2e4; p.d22 = 1.2e5; p.d33 = 9e6;  // all distinct
  const Vessel ves(p);
  auto g = test::rng(21);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int trial = 0; trial < 100; ++trial) {
    VesselState s;
    s.eta = {100 * U(g), 100 * U(g), 4 * U(g)};
    s.nu = {8 * U(g), 2 * U(g), 0.5 * U(g)};
    const Vec3 tau{1e5 * U(g), 0.0, 1e6 * U(g)};
    const Vec3 td{1e4 * U(g), 1e3 * U(g), 1e5 * U(g)};
    Vec3 ed, nd;
    ves.derivative(s, tau, td, ed, nd);
    const double psi = s.eta[2], u = s.nu[0], v = s.nu[1], r = s.nu[2];
    EXPECT_NEAR(ed[0], u * std::cos(psi) - v * std::sin(psi), 1e-12);
    EXPECT_NEAR(ed[1], u * std::sin(psi) + v * std::cos(psi), 1e-12);
    EXPECT_EQ(ed[2], r);
    EXPECT_NEAR(nd[0], (p.m22 * v * r - p.d11 * u + tau[0] + td[0]) / p.m11, 1e-12);
    EXPECT_NEAR(nd[1], (-p.m11 * u * r - p.d22 * v + td[1]) / p.m22, 1e-12);
    EXPECT_NEAR(nd[2], ((p.m11 - p.m22) * u * v - p.d33 * r + tau[2] + td[2]) / p.m33, 1e-12);
    // Matrix form M nu' = -C(nu) nu - D nu + tau + tau_d (eq. 2).
    Mat3 M = Vec3(p.m11, p.m22, p.m33).asDiagonal();
    Mat3 Dm = Vec3(p.d11, p.d22, p.d33).asDiagonal();
    Mat3 C;
    C << 0, 0, -p.m22 * v, 0, 0, p.m11 * u, p.m22 * v, -p.m11 * u, 0;
    const Vec3 rhs = -C * s.nu - Dm * s.nu + tau + td;
    EXPECT_LT((M * nd - rhs).norm(), 1e-9 * (1 + rhs.norm()));
    EXPECT_LT((ed - test::rotation(psi) * s.nu).norm(), 1e-12);
  }
}

TEST(Vessel, DerivativeIgnoresAnySwayInputPassedIn) {
  // The plant has no sway actuator: tau[1] never enters eq. 3.
  const Vessel ves{VesselParams{}};
  VesselState s;
  s.nu = {3, 0.5, 0.1};
  Vec3 ed0, nd0, ed1, nd1;
  ves.derivative(s, Vec3(1e4, 0, 1e5), Vec3::Zero(), ed0, nd0);
  ves.derivative(s, Vec3(1e4, 7e6, 1e5), Vec3::Zero(), ed1, nd1);
  EXPECT_EQ(nd0, nd1);
  EXPECT_EQ(ed0, ed1);
}

TEST(Vessel, UnforcedUndisturbedPlantLosesKineticEnergyStrictlyEveryStep) {
  const Vessel ves{VesselParams{}};
  const Vec3 nus[] = {{5, 1, 0.2}, {-3, 2, -0.1}, {0, 0, 0.5}, {0, 1.5, 0}, {10, -4, 0.3}};
  auto f = [&ves](double, const StateVec& x, StateVec& dx) {
    const VesselState s = vessel_state(x);
    Vec3 ed, nd;
    ves.derivative(s, Vec3::Zero(), Vec3::Zero(), ed, nd);
    dx.segment<3>(0) = ed;
    dx.segment<3>(3) = nd;
  };
  for (const Vec3& nu0 : nus) {
    StateVec x(6), k1(6);
    x << 10, -5, 0.7, nu0;
    Rk4Workspace<StateVec> ws(6);
    const double dt = 0.01;
    double T_prev = ves.kinetic_energy(nu0);
    ASSERT_GT(T_prev, 0);
    for (int n = 0; n < 3000; ++n) {  // 30 s
      f(n * dt, x, k1);
      rk4_step(f, n * dt, dt, x, k1, ws);
      const double T = ves.kinetic_energy(x.segment<3>(3));
      ASSERT_LT(T, T_prev) << "nu0 = " << nu0.transpose() << " step " << n;
      // dT/dt = -(d11 u^2 + d22 v^2 + d33 r^2): C(nu) is skew and does no work.
      T_prev = T;
    }
    EXPECT_LT(T_prev, 1e-2 * ves.kinetic_energy(nu0));
  }
}

TEST(Vessel, EnergyRateEqualsMinusDampingPowerBecauseCoriolisIsSkew) {
  const VesselParams p;
  const Vessel ves(p);
  auto g = test::rng(22);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int i = 0; i < 100; ++i) {
    VesselState s;
    s.eta = {0, 0, 3 * U(g)};
    s.nu = {10 * U(g), 3 * U(g), 0.5 * U(g)};
    Vec3 ed, nd;
    ves.derivative(s, Vec3::Zero(), Vec3::Zero(), ed, nd);
    const double Tdot = p.m11 * s.nu[0] * nd[0] + p.m22 * s.nu[1] * nd[1] + p.m33 * s.nu[2] * nd[2];
    const double diss = p.d11 * s.nu[0] * s.nu[0] + p.d22 * s.nu[1] * s.nu[1] + p.d33 * s.nu[2] * s.nu[2];
    EXPECT_NEAR(Tdot, -diss, 1e-9 * (1 + diss));
  }
}

TEST(Vessel, ApplyLimitsClipsBothChannelsAndAlwaysZeroesSway) {
  VesselParams p;
  p.tau_u_max = 1e4;
  p.tau_r_max = 2e5;
  const Vessel ves(p);
  EXPECT_EQ(ves.apply_limits(Vec3(5e4, 3.0, -7e5)), Vec3(1e4, 0, -2e5));
  EXPECT_EQ(ves.apply_limits(Vec3(-5e4, -3.0, 7e5)), Vec3(-1e4, 0, 2e5));
  EXPECT_EQ(ves.apply_limits(Vec3(5e3, 1e9, -1e5)), Vec3(5e3, 0, -1e5));
  EXPECT_TRUE(ves.saturated(Vec3(5e4, 0, 0)));
  EXPECT_TRUE(ves.saturated(Vec3(0, 0, -3e5)));
  EXPECT_FALSE(ves.saturated(Vec3(1e4, 1e9, 2e5)));  // at the limit is not beyond it
  // Unlimited (the paper): passes through, still no sway.
  const Vessel free{VesselParams{}};
  EXPECT_EQ(free.apply_limits(Vec3(1e12, 5.0, -1e12)), Vec3(1e12, 0, -1e12));
  EXPECT_FALSE(free.saturated(Vec3(1e12, 5.0, -1e12)));
  // Only one channel limited.
  VesselParams q;
  q.tau_r_max = 1.0;
  const Vessel half(q);
  EXPECT_EQ(half.apply_limits(Vec3(1e9, 1, 5)), Vec3(1e9, 0, 1));
}

// Collects applied and commanded inputs of a run.
struct InputSink final : SampleSink {
  std::vector<Vec3> tau, tau_cmd;
  std::vector<bool> sat;
  void on_sample(const Sample& s) override {
    tau.push_back(s.tau);
    tau_cmd.push_back(s.tau_cmd);
    sat.push_back(s.saturated);
  }
};

TEST(Vessel, ClosedLoopRunAppliesLimitsThePlantClipsNotTheController) {
  const Scenario sc = build_scenario(test::with(
      test::paper_scenario("paper_straight"),
      {"vessel.tau_u_max=2e4", "vessel.tau_r_max=5e5", "simulation.t_final=10"}));
  InputSink sink;
  const RunStatus st = run_simulation(sc, sink);
  ASSERT_FALSE(st.diverged) << st.diverged_reason;
  bool any_clipped = false;
  for (std::size_t i = 0; i < sink.tau.size(); ++i) {
    EXPECT_LE(std::fabs(sink.tau[i][0]), 2e4);
    EXPECT_LE(std::fabs(sink.tau[i][2]), 5e5);
    EXPECT_EQ(sink.tau[i][1], 0.0);
    EXPECT_EQ(sink.tau_cmd[i][1], 0.0);  // the controller never asks for sway either
    const bool beyond = std::fabs(sink.tau_cmd[i][0]) > 2e4 || std::fabs(sink.tau_cmd[i][2]) > 5e5;
    EXPECT_EQ(sink.sat[i], beyond);
    if (beyond) any_clipped = true;
  }
  EXPECT_TRUE(any_clipped) << "limits too loose to test clipping";
}

TEST(VesselModelError, ScalesThePlantButNotTheControllerOrObserverModel) {
  const json base = test::paper_scenario("paper_straight");
  const json with_err = test::with(base, {"model_error.m11=0.2", "model_error.m22=-0.1", "model_error.m33=0.5",
                                          "model_error.d11=0.3", "model_error.d22=-0.5", "model_error.d33=1.0"});
  const Scenario s0 = build_scenario(base);
  const Scenario s1 = build_scenario(with_err);
  // Plant scaled, nominal untouched.
  EXPECT_DOUBLE_EQ(s1.vessel.m11, 1.2e5 * 1.2);
  EXPECT_DOUBLE_EQ(s1.vessel.m22, 1.779e5 * 0.9);
  EXPECT_DOUBLE_EQ(s1.vessel.m33, 6.36e7 * 1.5);
  EXPECT_DOUBLE_EQ(s1.vessel.d11, 2.15e4 * 1.3);
  EXPECT_DOUBLE_EQ(s1.vessel.d22, 1.47e5 * 0.5);
  EXPECT_DOUBLE_EQ(s1.vessel.d33, 8.02e6 * 2.0);
  EXPECT_EQ(s1.nominal.m11, 1.2e5);
  EXPECT_EQ(s1.nominal.d33, 8.02e6);
  EXPECT_EQ(s0.vessel.m11, s0.nominal.m11);

  // The controller and observer compute exactly what they compute without model error.
  const VesselState xs{Vec3(-20, 15, 0.4), Vec3(3, 0.2, 0.05)};
  const RefPoint ref = s0.reference->eval(3.0);
  double xc[3] = {0.1, 0.3, -0.2}, xc_dot0[3], xc_dot1[3];
  DisturbanceEstimate est;
  est.tau_d_hat = {100, 10, 1000};
  est.tau_d_hat_dot = {1, 2, 3};
  ControlDiagnostics d0, d1;
  const Vec3 t0 = s0.controller->compute(3.0, xs, ref, est, xc, xc_dot0, d0);
  const Vec3 t1 = s1.controller->compute(3.0, xs, ref, est, xc, xc_dot1, d1);
  EXPECT_EQ(t0, t1);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(xc_dot0[i], xc_dot1[i]);
  double xo[9] = {-20.1, 15.2, 0.39, 2.9, 1.4, 0.05, 0.01, -0.02, 1e-5}, xo_dot0[9], xo_dot1[9];
  DisturbanceEstimate e0, e1;
  s0.observer->evaluate(3.0, xs, xo, e0, xo_dot0);
  s1.observer->evaluate(3.0, xs, xo, e1, xo_dot1);
  s0.observer->add_input(xs, t0, xo, xo_dot0);
  s1.observer->add_input(xs, t1, xo, xo_dot1);
  EXPECT_EQ(e0.tau_d_hat, e1.tau_d_hat);
  for (int i = 0; i < 9; ++i) EXPECT_EQ(xo_dot0[i], xo_dot1[i]) << i;

  // The closed loop's plant derivative uses the scaled vessel.
  ClosedLoop l0(s0), l1(s1);
  StateVec x = l0.initial_state();
  x.segment<3>(0) = xs.eta;
  x.segment<3>(3) = xs.nu;
  StateVec dx0(x.size()), dx1(x.size());
  l0.plant_derivative(3.0, x, t0, dx0);
  l1.plant_derivative(3.0, x, t0, dx1);
  const Vec3 td = s0.disturbance->eval(3.0);
  const auto& p = s1.vessel;
  const double u = xs.nu[0], v = xs.nu[1], r = xs.nu[2];
  EXPECT_NEAR(dx1[3], (p.m22 * v * r - p.d11 * u + t0[0] + td[0]) / p.m11, 1e-12);
  EXPECT_NEAR(dx1[4], (-p.m11 * u * r - p.d22 * v + td[1]) / p.m22, 1e-12);
  EXPECT_NEAR(dx1[5], ((p.m11 - p.m22) * u * v - p.d33 * r + t0[2] + td[2]) / p.m33, 1e-15);
  EXPECT_NE(dx0[3], dx1[3]);

  // The resolved scenario keeps the nominal vessel and the error separately:
  // rebuilding does not apply the error twice.
  const json res = s1.resolved();
  EXPECT_EQ(res["vessel"]["m11"].get<double>(), 1.2e5);
  EXPECT_EQ(res["model_error"]["m11"].get<double>(), 0.2);
  const Scenario s2 = build_scenario(res);
  EXPECT_EQ(s2.vessel.m11, s1.vessel.m11);
  EXPECT_EQ(s2.vessel.d33, s1.vessel.d33);
}

TEST(VesselModelError, RelativeErrorAtOrBelowMinusOneIsRejectedNamingTheKey) {
  const json base = test::paper_scenario("paper_straight");
  try {
    build_scenario(test::with(base, {"model_error.d22=-1"}));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("model_error.d22"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace usv
