// analysis/metrics.*: the accumulator alone on synthetic node sequences,
// against values computed here from the formulas (docs/mathematics.md
// section 9.1). Whole runs: metrics_runs_test.cpp; the packed form against the
// plain scalar accumulation: metrics_packed_test.cpp.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "analysis/metrics.hpp"
#include "experiments/run/run.hpp"
#include "experiments/sim/simulation.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

constexpr double kPi = 3.14159265358979323846;

StepInfo node(double t, double ep) {
  StepInfo s;
  s.t = t;
  s.ep = ep;
  return s;
}

// Feeds nodes t_k = k h, k = 0..n, built by `make(t)`.
template <class F>
RunMetrics feed(long n, double h, F make, double band = 1.0, double steady_start = 1e30) {
  MetricsAccumulator acc(band, steady_start);
  for (long k = 0; k <= n; ++k) acc.on_step(make(k * h));
  RunStatus st;
  st.t_end = n * h;
  return acc.result(st);
}

using test::rel;

TEST(MetricsAccumulator, RampGivesTheTrapezoidValuesOfIaeIseItae) {
  // e_p = a t on [0, T] with step h. The trapezoid is exact for the linear IAE,
  // a T^2 / 2; for a quadratic integrand it errs by (T h^2 / 12) f'' = T h^2 / 6
  // per unit coefficient: ISE = a^2 (T^3/3 + T h^2/6), ITAE = a (T^3/3 + T h^2/6).
  const double a = 0.7, T = 10.0, h = 0.01;
  const long n = 1000;
  const RunMetrics m = feed(n, h, [&](double t) { return node(t, a * t); }, 1e9);
  EXPECT_LT(rel(m[Metric::iae], a * T * T / 2), 1e-12);
  EXPECT_LT(rel(m[Metric::ise], a * a * (T * T * T / 3 + T * h * h / 6)), 1e-12);
  EXPECT_LT(rel(m[Metric::itae], a * (T * T * T / 3 + T * h * h / 6)), 1e-12);
  EXPECT_LT(rel(m[Metric::rms_ep], std::sqrt(a * a * (T * T / 3 + h * h / 6))), 1e-12);
  EXPECT_DOUBLE_EQ(m[Metric::final_ep], a * T);
}

TEST(MetricsAccumulator, StepInErrorIntegratesWithHalfAnIntervalAtTheJump) {
  // e_p = 0 before node k_s, E from it on: the trapezoid gives E (T - t_s) + E h / 2.
  const double E = 3.0, h = 0.01, T = 5.0;
  const long n = 500, ks = 200;
  const double ts = ks * h;
  const RunMetrics m = feed(n, h, [&](double t) { return node(t, t >= ts - 1e-12 ? E : 0.0); }, 1e9);
  EXPECT_LT(rel(m[Metric::iae], E * (T - ts) + E * h / 2), 1e-12);
  EXPECT_LT(rel(m[Metric::ise], E * E * (T - ts) + E * E * h / 2), 1e-12);
}

TEST(MetricsAccumulator, SinusoidalInputChattersFourAmplitudesPerPeriod) {
  // tau_u = A sin(w t): total variation 4 A per period, so 4 A f per unit time.
  const double A = 2.5e5, f = 0.5, w = 2 * kPi * f;
  auto make = [&](double t) {
    StepInfo s = node(t, 0);
    s.tau[0] = A * std::sin(w * t);
    s.tau[2] = -A * std::cos(w * t);
    return s;
  };
  // Nodes on the extremes (h divides a quarter period): exact up to rounding.
  const RunMetrics m = feed(10000, 1e-3, make);  // 10 s, 5 periods
  EXPECT_LT(rel(m[Metric::chattering_tau_u], 4 * A * f), 1e-9);
  EXPECT_LT(rel(m[Metric::chattering_tau_r], 4 * A * f), 1e-9);
  EXPECT_LT(rel(m[Metric::peak_tau_u], A), 1e-12);
  // effort: A^2 T / 2 over whole periods.
  EXPECT_LT(rel(m[Metric::effort_tau_u], A * A * 10.0 / 2), 1e-9);
  // Nodes off the extremes: within the discretisation, 1 - cos(w h / 2) relative.
  const double h = 0.0137;
  const long n = std::lround(10.0 / h);
  const RunMetrics m2 = feed(n, h, make);
  EXPECT_LT(rel(m2[Metric::chattering_tau_u], 4 * A * f), 2e-3);
}

TEST(MetricsAccumulator, SwitchingSequenceHasTotalVariationTwoPerSwitch) {
  const double h = 1e-3;
  const long n = 4000;
  const RunMetrics m = feed(n, h, [&](double t) {
    StepInfo s = node(t, 0);
    s.tau[0] = (std::lround(t / h) % 2 == 0) ? 1.0 : -1.0;
    return s;
  });
  // n switches over T = n h.
  EXPECT_LT(rel(m[Metric::chattering_tau_u], 2.0 * n / (n * h)), 1e-12);
  EXPECT_EQ(m[Metric::peak_tau_u], 1.0);
  EXPECT_LT(rel(m[Metric::effort_tau_u], n * h), 1e-12);
}

TEST(MetricsAccumulator, SettlingTimeIsTheFirstNodeAfterWhichTheErrorStaysInTheBand) {
  const std::vector<double> ep = {5, 0.5, 0.4, 2, 0.5, 0.3, 0.6, 0.2};
  MetricsAccumulator acc(1.0, 1e30);
  for (std::size_t k = 0; k < ep.size(); ++k) {
    StepInfo s = node(double(k), ep[k]);
    s.ue = ep[k] / 10;  // |(ue, ve)| < 0.1 from the same node on
    acc.on_step(s);
  }
  const RunMetrics m = acc.result(RunStatus{});
  EXPECT_EQ(m[Metric::settling_time], 4.0);
  EXPECT_EQ(m[Metric::peak_ep_after_settling], 0.6);
  EXPECT_EQ(m[Metric::settling_time_velocity], 4.0);
  // Never settles: null.
  MetricsAccumulator never(1.0, 1e30);
  for (int k = 0; k < 5; ++k) never.on_step(node(k, k == 4 ? 1.5 : 0.1));
  EXPECT_TRUE(std::isnan(never.result(RunStatus{})[Metric::settling_time]));
}

TEST(MetricsAccumulator, SaturatedFractionIsTheTrapezoidOfTheIndicator) {
  // Saturated on nodes 2..5 of 0..10 (h = 1): intervals [2,5] fully, [1,2] and [5,6] half: 4 of 10.
  MetricsAccumulator acc(1.0, 1e30);
  for (int k = 0; k <= 10; ++k) {
    StepInfo s = node(k, 0);
    s.saturated = k >= 2 && k <= 5;
    s.rate_saturated = k >= 7;  // [7, 10] fully, [6, 7] half: 3.5 of 10
    acc.on_step(s);
  }
  EXPECT_DOUBLE_EQ(acc.result(RunStatus{})[Metric::saturated_fraction], 0.4);
  EXPECT_DOUBLE_EQ(acc.result(RunStatus{})[Metric::rate_saturated_fraction], 0.35);
}

TEST(MetricsAccumulator, SteadyRmsIsNullWhenTheRunEndsBeforeItsWindow) {
  // Window from t = 75; the run stops (diverged) at 5 s.
  const RunMetrics early = feed(500, 0.01, [](double t) { return node(t, 2.0 + t); }, 1.0, 75.0);
  EXPECT_TRUE(std::isnan(early[Metric::rms_ep_steady]));
  EXPECT_TRUE(std::isfinite(early[Metric::rms_ep]));
  // A run through the window: RMS of e_p = 2 over [75, 100] is 2, with e_p = 9 before.
  const RunMetrics full = feed(10000, 0.01, [](double t) { return node(t, t < 75.0 - 1e-9 ? 9.0 : 2.0); }, 1.0, 75.0);
  EXPECT_LT(rel(full[Metric::rms_ep_steady], 2.0), 1e-12);
  // The window starts inside an interval: only its part after 75 s counts, e_p^2
  // interpolated there: e_p^2 = 4 + (t - 70), nodes 10 s apart.
  MetricsAccumulator acc(1.0, 75.0);
  for (double t : {60.0, 70.0, 80.0, 90.0}) acc.on_step(node(t, std::sqrt(4 + (t - 70))));
  // Exact for a linear e_p^2: mean over [75, 90] of 4 + (t - 70) = 4 + 12.5.
  EXPECT_LT(rel(acc.result(RunStatus{})[Metric::rms_ep_steady], std::sqrt(16.5)), 1e-12);
}

TEST(MetricsAccumulator, DisturbanceErrorsUseTheLumpedAndTheExternalDisturbance) {
  // tau_d = 1, lumped = 1 + 2 = 3, estimate 4: lumped error 1, external error 3, lumped RMS 3.
  MetricsAccumulator acc(1.0, 1e30);
  for (int k = 0; k <= 10; ++k) {
    StepInfo s = node(0.1 * k, 0);
    s.tau_d = Vec3(1, 1, 1);
    s.tau_d_lumped = Vec3(3, 3, 3);
    s.tau_d_hat = Vec3(4, 4, 4);
    acc.on_step(s);
  }
  const RunMetrics m = acc.result(RunStatus{});
  EXPECT_DOUBLE_EQ(m[Metric::dist_rms_error_u], 1.0);
  EXPECT_DOUBLE_EQ(m[Metric::dist_rms_error_ext_r], 3.0);
  EXPECT_DOUBLE_EQ(m[Metric::dist_rms_v], 3.0);
}

}  // namespace
}  // namespace usv
