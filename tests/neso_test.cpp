// observers/: the NESO of section 4 recovers the paper's disturbance on the
// closed loop, its initial state follows docs/mathematics.md section 4, its tau_d^ rate is the derivative
// along the flow, and the ideal observer returns the truth (pointwise identities
// of the tau_d^ forms and the model term: neso_identities_test.cpp).
#include <gtest/gtest.h>

#include <cmath>

#include "experiments/sim/closed_loop.hpp"
#include "experiments/sim/simulation.hpp"
#include "observers/ideal.hpp"
#include "observers/neso.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

struct DistSink final : SampleSink {
  std::vector<double> t;
  std::vector<Vec3> tau_d, tau_d_hat;
  void on_sample(const Sample& s) override {
    t.push_back(s.t);
    tau_d.push_back(s.tau_d);
    tau_d_hat.push_back(s.tau_d_hat);
  }
  // RMS of tau_d^ - tau_d and of tau_d over the samples with t > t0.
  void rms_after(double t0, Vec3& err, Vec3& truth) const {
    err.setZero();
    truth.setZero();
    int n = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (t[i] <= t0) continue;
      err += (tau_d_hat[i] - tau_d[i]).cwiseAbs2();
      truth += tau_d[i].cwiseAbs2();
      ++n;
    }
    err = (err / n).cwiseSqrt();
    truth = (truth / n).cwiseSqrt();
  }
};

Vec3 rms_error_ratio(const json& scenario, Vec3* err_out = nullptr, Vec3* truth_out = nullptr) {
  const Scenario sc = build_scenario(scenario);
  EXPECT_NE(dynamic_cast<const Neso*>(sc.observer.get()), nullptr);
  DistSink sink;
  const RunStatus st = run_simulation(sc, sink);
  EXPECT_FALSE(st.diverged) << st.diverged_reason;
  Vec3 err, truth;
  sink.rms_after(20.0, err, truth);
  if (err_out) *err_out = err;
  if (truth_out) *truth_out = truth;
  return err.cwiseQuotient(truth);
}

TEST(Neso, RecoversPaperStraightDisturbanceWithPrintedGainsToMeasuredAccuracy) {
  // Measured (RK4, dt = 1e-3, samples every 0.01 s with 20 < t <= 100 s):
  //   RMS(tau_d^ - tau_d) = [445.06 N, 24.43 N, 7885.0 N m]
  //   RMS(tau_d)          = [976.0 N, 66.92 N, 9652.4 N m]  -> ratios 0.456, 0.365, 0.817.
  // The printed gains give a slow observer: inside fal's linear zone (|e1| < 0.01)
  // the yaw channel is a linear ESO with gains (10, 318, 80), whose gain at the
  // 0.5 rad/s disturbance component is 0.45 with a 64 degree lag, so most of
  // tau_dr is not recovered. The paper does not quantify its estimation error.
  // These bounds are the measured values above plus about 5 %: a regression check
  // only (no analytic estimation error exists for the NESO inside this nonlinear
  // closed loop). The independent grounds of the observer are the constant-
  // disturbance recovery and the bandwidth scaling (observer_estimation_test.cpp,
  // below), and the finite-difference check of tau_d^'.
  Vec3 err, truth;
  const Vec3 ratio = rms_error_ratio(test::paper_scenario("paper_straight"), &err, &truth);
  EXPECT_LT(err[0], 470.0);
  EXPECT_LT(err[1], 26.0);
  EXPECT_LT(err[2], 8300.0);
  // Compensating with tau_d^ is better than with nothing in every channel.
  for (int i = 0; i < 3; ++i) EXPECT_LT(ratio[i], 0.85) << "channel " << i;
}

TEST(Neso, RecoversPaperCircleDisturbanceWithPrintedGainsToMeasuredAccuracy) {
  // Measured (t > 20 s of 200 s): RMS(tau_d^ - tau_d) = [10399 N, 1729.8 N, 163052 N m],
  // RMS(tau_d) = [98795 N, 9625.9 N, 1.0053e6 N m] -> ratios 0.105, 0.180, 0.162.
  // The strong eq. 50 disturbance drives |e1| beyond fal_delta, where fal's gain is higher.
  Vec3 err, truth;
  const Vec3 ratio = rms_error_ratio(test::paper_scenario("paper_circle"), &err, &truth);
  EXPECT_LT(err[0], 11000.0);
  EXPECT_LT(err[1], 1850.0);
  EXPECT_LT(err[2], 172000.0);
  for (int i = 0; i < 3; ++i) EXPECT_LT(ratio[i], 0.2) << "channel " << i;
}

json bandwidth_gains(double w0) {
  // Near-linear fal (alpha = 0.9) with the LESO bandwidth gains 3 w0, 3 w0^2, w0^3.
  auto v = [](double g) { return "[" + std::to_string(g) + "," + std::to_string(g) + "," + std::to_string(g) + "]"; };
  return test::with(test::paper_scenario("paper_straight"),
                    {"observer.gamma1=" + v(3 * w0), "observer.gamma2=" + v(3 * w0 * w0),
                     "observer.gamma3=" + v(w0 * w0 * w0), "observer.alpha2=[0.9,0.9,0.9]",
                     "observer.alpha3=[0.9,0.9,0.9]"});
}

TEST(Neso, EstimationErrorFallsInverselyWithObserverBandwidth) {
  // An ESO's error on a slowly varying disturbance is about (omega 3 / w0) tau_d:
  // halving it by doubling w0 shows the observer converges to the truth rather
  // than to some biased value. Measured ratios: w0 = 10: [0.117, 0.063, 0.124];
  // w0 = 20: [0.059, 0.032, 0.062].
  const Vec3 r10 = rms_error_ratio(bandwidth_gains(10));
  const Vec3 r20 = rms_error_ratio(bandwidth_gains(20));
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(r20[i], 0.07) << "channel " << i;
    EXPECT_GT(r10[i] / r20[i], 1.7) << "channel " << i;
    EXPECT_LT(r10[i] / r20[i], 2.3) << "channel " << i;
  }
}

TEST(Neso, InitialStateFollowsSpecMeasuredAndZeroOptions) {
  VesselState x0;
  x0.eta = {-50, 20, 0.6};
  x0.nu = {2.0, -0.5, 0.1};
  NesoParams p;
  const Neso measured(p, VesselParams{});
  double z[9];
  for (double& v : z) v = 123.0;
  measured.init_state(x0, z);
  const Vec3 jn = test::rotation(0.6) * x0.nu;
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(z[i], x0.eta[i]) << "z1";
    EXPECT_NEAR(z[3 + i], jn[i], 1e-15) << "z2 = J(psi0) nu0";
    EXPECT_EQ(z[6 + i], 0.0) << "z3";
  }
  p.init = "zero";
  const Neso zero(p, VesselParams{});
  for (double& v : z) v = 123.0;
  zero.init_state(x0, z);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(z[i], x0.eta[i]);
    EXPECT_EQ(z[3 + i], 0.0);
    EXPECT_EQ(z[6 + i], 0.0);
  }
}

TEST(Neso, ClosedLoopInitialStatePlacesObserverAfterController) {
  const Scenario sc = build_scenario(test::paper_scenario("paper_circle"));
  ClosedLoop loop(sc);
  const StateVec x = loop.initial_state();
  const int o = loop.observer_offset();
  ASSERT_EQ(x.size(), o + 9);
  const Vec3 jn = test::rotation(sc.initial.eta[2]) * sc.initial.nu;
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(x[o + i], sc.initial.eta[i]);
    EXPECT_NEAR(x[o + 3 + i], jn[i], 1e-15);
    EXPECT_EQ(x[o + 6 + i], 0.0);
  }
  EXPECT_EQ(x[o + 5], 0.5235987755982988);  // circle: r0 = pi/6 as printed
}

TEST(Neso, PaperAndCorrectedRunsGiveDifferentEstimatesOnTheClosedLoop) {
  // On paper_circle psi sweeps through every heading: the two forms must differ.
  const json base = test::with(test::paper_scenario("paper_circle"), {"simulation.t_final=20"});
  const Scenario sc = build_scenario(base);
  const Scenario sp = build_scenario(test::with(base, {"observer.tau_d_hat_form=paper"}));
  DistSink a, b;
  run_simulation(sc, a);
  run_simulation(sp, b);
  ASSERT_EQ(a.t.size(), b.t.size());
  double max_diff = 0;
  for (std::size_t i = 0; i < a.t.size(); ++i) max_diff = std::max(max_diff, (a.tau_d_hat[i] - b.tau_d_hat[i]).norm());
  EXPECT_GT(max_diff, 1.0);
}

TEST(Neso, TauDHatRateMatchesFiniteDifferenceAlongTheFlow) {
  // tau_d^' = M (J'^T z3^ + J^T z3^') in closed form (docs/mathematics.md section 4): check by
  // central differences of tau_d^ along the closed-loop flow, both forms.
  for (const char* form : {"corrected", "paper"}) {
    const Scenario sc = build_scenario(test::with(test::paper_scenario("paper_circle"),
                                                  {std::string("observer.tau_d_hat_form=") + form}));
    ClosedLoop loop(sc);
    StateVec x = loop.initial_state();
    const int o = loop.observer_offset();
    auto g = test::rng(31);
    std::uniform_real_distribution<double> U(-1, 1);
    for (int trial = 0; trial < 20; ++trial) {
      const double t = 10 + 5 * trial;
      const RefPoint ref = sc.reference->eval(t);
      x[0] = ref.xd + 10 * U(g); x[1] = ref.yd + 10 * U(g); x[2] = 3 * U(g);
      x[3] = 8 + 2 * U(g); x[4] = U(g); x[5] = 0.2 * U(g);
      // e1 well outside fal_delta so fal is smooth there.
      for (int i = 0; i < 3; ++i) x[o + i] = x[i] + (0.05 + 0.1 * std::fabs(U(g))) * (U(g) > 0 ? 1 : -1);
      for (int i = 3; i < 9; ++i) x[o + i] = U(g);
      StateVec dx(x.size());
      loop.derivative(t, x, dx);
      auto est = [&](double tt, const StateVec& y) {
        DisturbanceEstimate e;
        double dz[9];
        sc.observer->evaluate(tt, vessel_state(y), y.data() + o, e, dz);
        return e;
      };
      const double h = 1e-6;
      const Vec3 fd = (est(t + h, x + h * dx).tau_d_hat - est(t - h, x - h * dx).tau_d_hat) / (2 * h);
      const Vec3 an = est(t, x).tau_d_hat_dot;
      EXPECT_LT((fd - an).norm(), 1e-5 * (1 + an.norm())) << form << " trial " << trial << ": fd "
                                                          << fd.transpose() << " closed form " << an.transpose();
    }
  }
}

TEST(IdealObserver, ReturnsExactlyTheTrueDisturbanceAndItsRate) {
  const Scenario sc = build_scenario(test::with(test::paper_scenario("paper_circle"), {"observer.type=ideal"}));
  ASSERT_NE(dynamic_cast<const IdealObserver*>(sc.observer.get()), nullptr);
  EXPECT_EQ(sc.observer->state_size(), 0);
  VesselState x;
  x.eta = {1, 2, 0.7};
  for (double t : {0.0, 0.37, 12.5, 99.99, 200.0}) {
    DisturbanceEstimate e;
    sc.observer->evaluate(t, x, nullptr, e, nullptr);
    EXPECT_EQ(e.tau_d_hat, sc.disturbance->eval(t)) << t;
    EXPECT_EQ(e.tau_d_hat_dot, sc.disturbance->rate(t)) << t;
  }
  // And on a run: every recorded tau_d^ equals tau_d bit for bit.
  DistSink sink;
  const Scenario s2 = build_scenario(test::with(test::paper_scenario("paper_straight"),
                                                {"observer.type=ideal", "simulation.t_final=5"}));
  run_simulation(s2, sink);
  ASSERT_EQ(sink.t.size(), 501u);
  for (std::size_t i = 0; i < sink.t.size(); ++i) ASSERT_EQ(sink.tau_d_hat[i], sink.tau_d[i]) << sink.t[i];
}

TEST(IdealObserver, DisturbanceRateIsTheTimeDerivativeOfTheDisturbance) {
  const Scenario sc = build_scenario(test::paper_scenario("paper_circle"));
  for (double t : {0.0, 3.3, 17.0, 150.0}) {
    const double h = 1e-5;
    const Vec3 fd = (sc.disturbance->eval(t + h) - sc.disturbance->eval(t - h)) / (2 * h);
    EXPECT_LT((fd - sc.disturbance->rate(t)).norm(), 1e-6 * (1 + fd.norm())) << t;
  }
  // eq. 50 at t = 0: tau_du = 1e5 (0 + 1), tau_dv = 1e4 (0 + 1), tau_dr = 1e6 (0 + 1).
  EXPECT_EQ(sc.disturbance->eval(0.0), Vec3(1e5, 1e4, 1e6));
}

TEST(NoObserver, ReturnsZero) {
  const Scenario sc = build_scenario(test::with(test::paper_scenario("paper_straight"), {"observer.type=none"}));
  DisturbanceEstimate e;
  e.tau_d_hat = {1, 2, 3};
  e.tau_d_hat_dot = {1, 2, 3};
  sc.observer->evaluate(1.0, VesselState{}, nullptr, e, nullptr);
  EXPECT_EQ(e.tau_d_hat, Vec3::Zero());
  EXPECT_EQ(e.tau_d_hat_dot, Vec3::Zero());
}

}  // namespace
}  // namespace usv
