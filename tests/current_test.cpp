// The ocean current (plants/current.hpp): the drift of an unactuated vessel to
// the current's velocity (the analytic steady state nu_r = 0 of a diagonal
// damping model, and the exact surge step response when the current is along
// the heading), the Gauss-Markov speed and direction against their parameters,
// rate() against finite differences, determinism, and the section's keys.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/params.hpp"
#include "core/random.hpp"
#include "plants/current.hpp"

namespace usv {
namespace {

// RK4 of the unactuated vessel (tau = tau_d = 0) in the current from x0 over [0, t1].
VesselState drift(const VesselParams& p, const Current& cur, VesselState x, double t1, double h) {
  auto f = [&](double t, const VesselState& s, VesselState& d) {
    double V[2], Vd[2];
    cur.eval(t, V, Vd);
    derivative_in_current(p, std::cos(s.eta[2]), std::sin(s.eta[2]), s, Vec3::Zero(), Vec3::Zero(), V, Vd, d.eta,
                          d.nu);
  };
  auto axpy = [](const VesselState& a, double k, const VesselState& b) {
    VesselState o;
    o.eta = a.eta + k * b.eta;
    o.nu = a.nu + k * b.nu;
    return o;
  };
  const long n = std::lround(t1 / h);
  for (long i = 0; i < n; ++i) {
    const double t = i * h;
    VesselState k1, k2, k3, k4;
    f(t, x, k1);
    f(t + h / 2, axpy(x, h / 2, k1), k2);
    f(t + h / 2, axpy(x, h / 2, k2), k3);
    f(t + h, axpy(x, h, k3), k4);
    x.eta += h / 6 * (k1.eta + 2 * k2.eta + 2 * k3.eta + k4.eta);
    x.nu += h / 6 * (k1.nu + 2 * k2.nu + 2 * k3.nu + k4.nu);
  }
  return x;
}

Current constant_current(double speed, double direction) {
  CurrentParams p;
  p.type = "constant";
  p.speed = speed;
  p.direction = direction;
  return Current(p, 0, 100.0);
}

TEST(Current, UnactuatedVesselDriftsToTheCurrentsVelocity) {
  const VesselParams p;  // Table 1: time constants m/d of 5.6 s, 1.2 s, 7.9 s
  const double Vc = 0.8, beta = 2.1;
  const Current cur = constant_current(Vc, beta);
  VesselState x;
  x.eta = Vec3(10.0, -5.0, 0.4);  // at rest, the current across the bow
  const VesselState end = drift(p, cur, x, 300.0, 0.01);
  const double c = std::cos(end.eta[2]), s = std::sin(end.eta[2]);
  // Earth-frame velocity J(psi) nu -> [Vx, Vy], r -> 0: nu_r decays as exp(-t d/m), ~e^-38 after 300 s.
  EXPECT_NEAR(end.nu[0] * c - end.nu[1] * s, Vc * std::cos(beta), 1e-9);
  EXPECT_NEAR(end.nu[0] * s + end.nu[1] * c, Vc * std::sin(beta), 1e-9);
  EXPECT_NEAR(end.nu[2], 0.0, 1e-12);
}

TEST(Current, CurrentAlongTheHeadingGivesTheSurgeStepResponse) {
  // beta = psi: v_r = r = 0 stay 0, and m11 u_r' = -d11 u_r from u_r(0) = -Vc:
  //   u(t) = Vc (1 - exp(-d11 t / m11)),  x(t) = x0 + cos(psi) Vc (t - m11/d11 (1 - exp(-d11 t / m11))).
  const VesselParams p;
  const double Vc = 0.5, psi = -0.7, k = p.d11 / p.m11;
  const Current cur = constant_current(Vc, psi);
  VesselState x;
  x.eta = Vec3(0.0, 0.0, psi);
  for (double t : {1.0, 5.0, 20.0}) {
    const VesselState e = drift(p, cur, x, t, 1e-3);
    const double u = Vc * -std::expm1(-k * t);
    const double along = Vc * (t + std::expm1(-k * t) / k);
    EXPECT_NEAR(e.nu[0], u, 1e-12) << t;
    EXPECT_NEAR(e.nu[1], 0.0, 1e-12) << t;
    EXPECT_NEAR(e.nu[2], 0.0, 1e-15) << t;
    EXPECT_NEAR(e.eta[0], std::cos(psi) * along, 1e-10) << t;
    EXPECT_NEAR(e.eta[1], std::sin(psi) * along, 1e-10) << t;
  }
}

TEST(Current, ZeroCurrentIsTheVesselsOwnDerivative) {
  const VesselParams p;
  const Vessel vessel(p);
  VesselState x;
  x.eta = Vec3(3.0, -2.0, 0.9);
  x.nu = Vec3(1.7, -0.3, 0.02);
  const Vec3 tau(1e5, 0, -3e5), tau_d(2e4, -1e3, 4e5);
  const double V[2] = {0, 0}, Vd[2] = {0, 0};
  Vec3 e1, n1, e2, n2;
  vessel.derivative(x, tau, tau_d, e1, n1);
  derivative_in_current(p, std::cos(x.eta[2]), std::sin(x.eta[2]), x, tau, tau_d, V, Vd, e2, n2);
  // Within rounding: the vessel multiplies by 1/m and takes cos, sin from fast_sincos (~1 ulp).
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(e1[i], e2[i], 1e-15 * (1 + std::fabs(e1[i])));
    EXPECT_NEAR(n1[i], n2[i], 1e-15 * std::fabs(n1[i]));
  }
}

CurrentParams gm(double speed, double sd_speed, double direction, double sd_dir, double T, double h, double H) {
  CurrentParams p;
  p.type = "gauss_markov";
  p.speed = speed;
  p.speed_std = sd_speed;
  p.direction = direction;
  p.direction_std = sd_dir;
  p.speed_time_constant = T;
  p.direction_time_constant = 2 * T;
  p.h = h;
  p.horizon = H;
  return p;
}

TEST(Current, GaussMarkovSpeedAndDirectionMatchTheirParameters) {
  // A scalar process of N grid values with correlation phi per step: the sample mean's
  // standard error is sd sqrt((1 + phi) / ((1 - phi) N)).
  const double mean = 0.6, sd = 0.1, T = 20.0, h = 1.0;
  const long N = 400000;
  const GaussMarkovSignal sig(mean, sd, T, h, static_cast<double>(N - 2) * h, rng::derive_seed(42, "current", 0));
  ASSERT_EQ(sig.grid_size(), N);
  double s1 = 0, s2 = 0, lag = 0;
  for (long k = 0; k < N; ++k) {
    const double d = sig.grid_value(k) - mean;
    s1 += d;
    s2 += d * d;
    if (k > 0) lag += d * (sig.grid_value(k - 1) - mean);
  }
  const double phi = std::exp(-h / T);
  const double se_mean = sd * std::sqrt((1 + phi) / ((1 - phi) * N));
  EXPECT_NEAR(s1 / N, 0.0, 4 * se_mean);
  // The variance's and lag-1 covariance's standard errors of an AR(1) are ~ sd^2 sqrt(2 (1 + phi^2) / ((1 - phi^2) N)).
  const double se_var = sd * sd * std::sqrt(2 * (1 + phi * phi) / ((1 - phi * phi) * N));
  EXPECT_NEAR(s2 / N, sd * sd, 4 * se_var);
  EXPECT_NEAR(lag / (N - 1), phi * sd * sd, 4 * se_var);
}

TEST(Current, GaussMarkovRateIsTheDerivativeAndTheCurrentIsDeterministic) {
  const CurrentParams p = gm(0.5, 0.2, 1.0, 0.3, 30.0, 0.5, 200.0);
  const Current a(p, 7, 0.0), b(p, 7, 0.0), other(p, 8, 0.0);
  bool differs = false;
  for (double t : {0.3, 1.26, 17.9, 100.01, 150.5 + 1e-3}) {
    double V[2], Vd[2], Vb[2], Vbd[2], Vp[2], Vm[2], dummy[2], Vo[2];
    a.eval(t, V, Vd);
    b.eval(t, Vb, Vbd);
    other.eval(t, Vo, dummy);
    EXPECT_EQ(V[0], Vb[0]);
    EXPECT_EQ(V[1], Vb[1]);
    EXPECT_EQ(Vd[0], Vbd[0]);
    differs = differs || V[0] != Vo[0];
    const double e = 1e-5;
    a.eval(t + e, Vp, dummy);
    a.eval(t - e, Vm, dummy);
    for (int i = 0; i < 2; ++i) EXPECT_NEAR(Vd[i], (Vp[i] - Vm[i]) / (2 * e), 1e-6) << t;
  }
  EXPECT_TRUE(differs);
  // A longer horizon extends the same realisation.
  CurrentParams longer = p;
  longer.horizon = 400.0;
  const Current c(longer, 7, 0.0);
  double V[2], Vd[2], W[2], Wd[2];
  a.eval(123.4, V, Vd);
  c.eval(123.4, W, Wd);
  EXPECT_EQ(V[0], W[0]);
  EXPECT_EQ(V[1], W[1]);
}

TEST(Current, SectionKeysAreReadCheckedAndWrittenBack) {
  EXPECT_EQ(read_current(json::object(), "current").type, "none");
  EXPECT_EQ(write_current(read_current(json::object(), "current")), json({{"type", "none"}}));
  const CurrentParams c = read_current(json{{"type", "constant"}, {"speed", 0.5}, {"direction", 1.0}}, "current");
  EXPECT_EQ(write_current(c), json({{"type", "constant"}, {"speed", 0.5}, {"direction", 1.0}}));
  const json g = write_current(read_current(json{{"type", "gauss_markov"}}, "current"));
  for (const char* k : {"speed", "direction", "speed_std", "direction_std", "speed_time_constant",
                        "direction_time_constant", "h", "horizon"})
    EXPECT_TRUE(g.contains(k)) << k;
  auto message = [](const json& j) {
    try {
      read_current(j, "current");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message({{"type", "river"}}).find("current.type"), std::string::npos);
  EXPECT_NE(message({{"type", "none"}, {"speed", 1.0}}).find("current.speed: unknown key"), std::string::npos);
  EXPECT_NE(message({{"type", "constant"}, {"speed_std", 1.0}}).find("current.speed_std: unknown"), std::string::npos);
  EXPECT_NE(message({{"type", "gauss_markov"}, {"speed_std", -1.0}}).find("current.speed_std"), std::string::npos);
  EXPECT_NE(message({{"type", "gauss_markov"}, {"h", 0.0}}).find("current.h"), std::string::npos);
  EXPECT_NE(message({{"type", "constant"}, {"speed", "fast"}}).find("current.speed"), std::string::npos);
  // The grid's size is checked when the current is built.
  EXPECT_THROW(Current(read_current(json{{"type", "gauss_markov"}, {"h", 1e-6}, {"horizon", 1e6}}, "current"), 0, 0),
               InputError);
}

}  // namespace
}  // namespace usv
