// The actuator model (plants/actuator.hpp): the lag's step response against
// 1 - exp(-t/T), a ramp command faster than the rate limit applied at exactly
// the limit, the magnitude limit, the exact per-step form against the
// continuous form integrated finely, a pure rate limiter, and the keys' checks.
#include <gtest/gtest.h>

#include <cmath>

#include "core/params.hpp"
#include "plants/actuator.hpp"

namespace usv {
namespace {

VesselParams actuated(double rate_u, double rate_r, double T) {
  VesselParams p;
  p.tau_u_rate_max = rate_u;
  p.tau_r_rate_max = rate_r;
  p.actuator_time_constant = T;
  return p;
}

// The continuous form integrated by RK4 with step h under the command tau_c(t).
template <class Command>
void integrate(const Actuator& act, Command tau_c, double* a, double t0, double t1, double h) {
  const long n = std::lround((t1 - t0) / h);
  for (long k = 0; k < n; ++k) {
    const double t = t0 + k * h;
    double k1[2], k2[2], k3[2], k4[2], y[2];
    act.derivative(tau_c(t), a, k1);
    for (int i = 0; i < 2; ++i) y[i] = a[i] + 0.5 * h * k1[i];
    act.derivative(tau_c(t + 0.5 * h), y, k2);
    for (int i = 0; i < 2; ++i) y[i] = a[i] + 0.5 * h * k2[i];
    act.derivative(tau_c(t + 0.5 * h), y, k3);
    for (int i = 0; i < 2; ++i) y[i] = a[i] + h * k3[i];
    act.derivative(tau_c(t + h), y, k4);
    for (int i = 0; i < 2; ++i) a[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
}

TEST(Actuator, OffByDefaultAppliesTheClippedCommand) {
  VesselParams p;
  EXPECT_FALSE(p.actuator_dynamics());
  p.tau_u_max = 3e5;
  const Actuator act(p, 1e-3);
  EXPECT_FALSE(act.on());
  const double a[2] = {7.0, 8.0};  // ignored
  const Vec3 tau = act.applied(Vec3(5e5, 1e4, -2e6), a);
  EXPECT_EQ(tau[0], 3e5);
  EXPECT_EQ(tau[1], 0.0);
  EXPECT_EQ(tau[2], -2e6);
}

TEST(Actuator, LagStepResponseIsOneMinusExp) {
  const double T = 2.0, step_u = 1e5, step_r = -4e6;
  const Actuator act(actuated(0, 0, T), 1e-3);
  ASSERT_TRUE(act.on());
  const Vec3 cmd(step_u, 0, step_r);
  double a[2] = {0, 0};
  act.init_state(Vec3::Zero(), a);
  double t = 0;
  for (double t_next : {0.5, 1.0, 2.0, 5.0, 10.0}) {
    integrate(act, [&](double) { return cmd; }, a, t, t_next, 1e-3);
    t = t_next;
    const double expect = 1 - std::exp(-t / T);
    EXPECT_NEAR(a[0], step_u * expect, 1e-9 * step_u) << t;
    EXPECT_NEAR(a[1], step_r * expect, 1e-9 * std::fabs(step_r)) << t;
    // The exact form from rest.
    const double z[2] = {0, 0};
    double e[2];
    act.advance(cmd, z, t, e);
    EXPECT_NEAR(e[0], step_u * expect, 1e-12 * step_u) << t;
    EXPECT_NEAR(e[1], step_r * expect, 1e-12 * std::fabs(step_r)) << t;
  }
  EXPECT_FALSE(act.rate_limited(cmd, a));
}

TEST(Actuator, RampFasterThanTheRateLimitIsAppliedAtTheLimit) {
  // Command ramp 1e5 N/s and 2e6 N m/s; limits 2e4 N/s and 3e5 N m/s; lag 0.5 s.
  const double Ru = 2e4, Rr = 3e5, T = 0.5;
  const Actuator act(actuated(Ru, Rr, T), 1e-3);
  auto cmd = [](double t) { return Vec3(1e5 * t, 0, 2e6 * t); };
  double a[2] = {0, 0};
  // Once the command leads by more than R T the rate is clipped: from t = 0.1 s (u) and 0.15 s (r) on
  // (the lag's rate e/T would be 1e5 t / 0.5 and 2e6 t / 0.5). Measure the slope on [2, 6] s.
  integrate(act, cmd, a, 0.0, 2.0, 1e-3);
  const double a2[2] = {a[0], a[1]};
  EXPECT_TRUE(act.rate_limited(cmd(2.0), a));
  integrate(act, cmd, a, 2.0, 6.0, 1e-3);
  EXPECT_NEAR((a[0] - a2[0]) / 4.0, Ru, 1e-9 * Ru);
  EXPECT_NEAR((a[1] - a2[1]) / 4.0, Rr, 1e-9 * Rr);
  double rate[2];
  act.derivative(cmd(6.0), a, rate);
  EXPECT_EQ(rate[0], Ru);
  EXPECT_EQ(rate[1], Rr);
}

TEST(Actuator, MagnitudeLimitBoundsTheTarget) {
  VesselParams p = actuated(0, 0, 1.0);
  p.tau_u_max = 3e5;
  p.tau_r_max = 2e6;
  const Actuator act(p, 1e-3);
  const Vec3 cmd(1e7, 0, -1e8);
  double a[2] = {0, 0};
  integrate(act, [&](double) { return cmd; }, a, 0.0, 30.0, 1e-2);
  EXPECT_NEAR(a[0], 3e5, 1e-6);
  EXPECT_NEAR(a[1], -2e6, 1e-5);
  EXPECT_LE(a[0], 3e5);
  EXPECT_GE(a[1], -2e6);
}

TEST(Actuator, ExactFormMatchesTheContinuousFormUnderAHeldCommand) {
  // Start far from the target (rate limited first, then the lag), both signs, many horizons.
  const Actuator act(actuated(5e4, 1e6, 0.8), 1e-4);
  for (const Vec3& cmd : {Vec3(2e5, 0, -3e6), Vec3(-1e5, 0, 5e5), Vec3(1e3, 0, 1e3)}) {
    for (double h : {0.01, 0.3, 1.0, 2.5, 7.0}) {
      const double a0[2] = {3e4, 2e5};
      double a[2] = {a0[0], a0[1]}, e[2];
      integrate(act, [&](double) { return cmd; }, a, 0.0, h, 1e-4);
      act.advance(cmd, a0, h, e);
      // RK4 across the kink where the clip stops acting: first order in the step there, 1e-4 * R * h.
      EXPECT_NEAR(e[0], a[0], 5e4 * 1e-4) << h;
      EXPECT_NEAR(e[1], a[1], 1e6 * 1e-4) << h;
    }
  }
}

TEST(Actuator, PureRateLimiterMovesAtTheRateThenHolds) {
  const Actuator act(actuated(1e4, 0, 0), 1e-3);
  ASSERT_TRUE(act.dynamic(0));
  ASSERT_FALSE(act.dynamic(1));  // yaw: neither a rate limit nor a lag
  const Vec3 cmd(5e4, 0, 7e5);
  const double a0[2] = {0, 0};
  double e[2];
  act.advance(cmd, a0, 2.0, e);
  EXPECT_EQ(e[0], 2e4);  // 1e4 N/s for 2 s
  act.advance(cmd, a0, 6.0, e);
  EXPECT_EQ(e[0], 5e4);  // reached after 5 s
  EXPECT_EQ(act.applied(cmd, e)[2], 7e5);
  // The continuous form: the rate limit, then a lag of min_lag = 1e-3 s.
  double a[2] = {0, 0};
  integrate(act, [&](double) { return cmd; }, a, 0.0, 2.0, 1e-3);
  EXPECT_NEAR(a[0], 2e4, 1e-6);
  integrate(act, [&](double) { return cmd; }, a, 2.0, 6.0, 1e-3);
  EXPECT_NEAR(a[0], 5e4, 1e-6);
}

TEST(Actuator, KeysAreCheckedAndNamed) {
  for (const char* key : {"tau_u_rate_max", "tau_r_rate_max", "actuator_time_constant"}) {
    const json j = {{key, -1.0}};
    try {
      read_params<VesselParams>(j, "vessel", false);
      ADD_FAILURE() << key;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("vessel.") + key), std::string::npos) << e.what();
    }
  }
  const VesselParams p = read_params<VesselParams>(json{{"tau_u_rate_max", 1e5}}, "vessel", false);
  EXPECT_EQ(p.tau_u_rate_max, 1e5);
  EXPECT_TRUE(p.actuator_dynamics());
  EXPECT_EQ(write_params(p)["actuator_time_constant"], 0.0);
}

}  // namespace
}  // namespace usv
