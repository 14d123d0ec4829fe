// analysis/metrics.* on whole runs: the metrics accumulate at the accepted
// integration nodes (docs/mathematics.md section 9.1), so they do not depend on
// simulation.output_interval (rk4, dp5, sampled data); the lumped disturbance,
// the guarded-b count and wall time. The accumulator alone: metrics_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

#include "analysis/metrics.hpp"
#include "experiments/run/run.hpp"
#include "experiments/sim/simulation.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

using test::rel;

// ---------------------------------------------------------------------------
// Whole runs.

struct Capture final : SampleSink {
  std::vector<Sample> samples;
  std::vector<StepInfo> steps;
  void on_sample(const Sample& s) override { samples.push_back(s); }
  void on_step(const StepInfo& s) override { steps.push_back(s); }
};

RunMetrics metrics_of(const json& j, RunStatus* st_out = nullptr, Capture* cap = nullptr) {
  const Scenario s = build_scenario(j);
  MetricsAccumulator acc(s.metrics.settling_band, (1.0 - s.metrics.steady_fraction) * s.sim.t_final,
                         s.metrics.velocity_band);
  Capture local;
  SinkFanout both({&acc, cap ? cap : &local});
  const RunStatus st = run_simulation(s, both);
  EXPECT_FALSE(st.diverged) << st.diverged_reason;
  if (st_out) *st_out = st;
  return acc.result(st);
}

// Integrals and every other deterministic metric agree to 1e-9 relative
// (settling times within one step).
void expect_same_metrics(const RunMetrics& a, const RunMetrics& b, double step, const std::string& label) {
  for (const auto& d : metric_schema()) {
    if (!d.deterministic) continue;
    const double x = a[d.id], y = b[d.id];
    if (std::isnan(x) || std::isnan(y)) {
      EXPECT_EQ(std::isnan(x), std::isnan(y)) << label << ": " << d.name;
      continue;
    }
    if (d.id == Metric::settling_time || d.id == Metric::settling_time_velocity)
      EXPECT_LE(std::fabs(x - y), step * (1 + 1e-9)) << label << ": " << d.name;
    else
      EXPECT_LE(std::fabs(x - y), 1e-9 * std::max(std::fabs(x), 1e-300)) << label << ": " << d.name << " " << x
                                                                           << " vs " << y;
  }
}

void expect_independent_of_output_interval(const std::vector<std::string>& sets, double step,
                                           const std::string& label) {
  json base = test::with(test::paper_scenario("paper_straight"), sets);
  base["simulation"]["t_final"] = 20.0;
  RunStatus fine_st, coarse_st;
  Capture fine_cap, coarse_cap;
  const RunMetrics fine = metrics_of(test::with(base, {"simulation.output_interval=0.001"}), &fine_st, &fine_cap);
  const RunMetrics coarse = metrics_of(test::with(base, {"simulation.output_interval=0.1"}), &coarse_st, &coarse_cap);
  EXPECT_EQ(fine_cap.samples.size(), 20001u) << label;
  EXPECT_EQ(coarse_cap.samples.size(), 201u) << label;
  EXPECT_EQ(fine_st.steps, coarse_st.steps) << label;
  EXPECT_EQ(fine_cap.steps.size(), coarse_cap.steps.size()) << label;
  expect_same_metrics(fine, coarse, step, label);
}

TEST(MetricsAtStepRate, Rk4MetricsDoNotDependOnOutputInterval) {
  expect_independent_of_output_interval({}, 1e-3, "rk4");
}

TEST(MetricsAtStepRate, SampledDataMetricsDoNotDependOnOutputInterval) {
  expect_independent_of_output_interval({"simulation.control_period=0.01"}, 0.01, "sampled data");
}

TEST(MetricsAtStepRate, Dp5MetricsDoNotDependOnOutputInterval) {
  expect_independent_of_output_interval({"simulation.integrator=dp5"}, 0.1, "dp5");
}

TEST(MetricsAtStepRate, SignSmcChatteringDoesNotDropWithACoarserOutputInterval) {
  json base = test::with(test::paper_scenario("paper_straight"), {"controller.type=smc", "simulation.t_final=20"});
  ASSERT_EQ(build_scenario(base).resolved()["controller"]["switching"], "sign");
  const RunMetrics fine = metrics_of(test::with(base, {"simulation.output_interval=0.001"}));
  const RunMetrics coarse = metrics_of(test::with(base, {"simulation.output_interval=0.1"}));
  EXPECT_GT(fine[Metric::chattering_tau_r], 0.0);
  EXPECT_EQ(fine[Metric::chattering_tau_r], coarse[Metric::chattering_tau_r]);
  EXPECT_EQ(fine[Metric::chattering_tau_u], coarse[Metric::chattering_tau_u]);
}

TEST(MetricsAtStepRate, ChatteringCountsEveryStepNotEveryOutputSample) {
  // The total variation over the nodes (every dt) is at least that over the
  // output samples (every 0.1 s), and much more when the input varies between
  // samples (binn_ntsm's tau_r on paper_straight).
  for (const char* type : {"smc", "binn_ntsm"}) {
    json j = test::with(test::paper_scenario("paper_straight"), {std::string("controller.type=") + type,
                                                               "simulation.t_final=10",
                                                               "simulation.output_interval=0.1"});
    Capture cap;
    const RunMetrics m = metrics_of(j, nullptr, &cap);
    double tv = 0;
    for (std::size_t i = 1; i < cap.samples.size(); ++i)
      tv += std::fabs(cap.samples[i].tau[2] - cap.samples[i - 1].tau[2]);
    double tv_steps = 0;
    for (std::size_t i = 1; i < cap.steps.size(); ++i) tv_steps += std::fabs(cap.steps[i].tau[2] - cap.steps[i - 1].tau[2]);
    EXPECT_LT(rel(m[Metric::chattering_tau_r] * 10.0, tv_steps), 1e-12) << type;
    EXPECT_GE(tv_steps, tv * (1 - 1e-12)) << type;
    if (std::string(type) == "binn_ntsm") {
      EXPECT_GT(tv_steps, 1.5 * tv) << type;
    }
  }
}

// --- the lumped disturbance ---------------------------------------------------

TEST(LumpedDisturbance, WithoutModelErrorItIsTheExternalDisturbanceBitForBit) {
  json j = test::paper_scenario("paper_straight");
  j["simulation"]["t_final"] = 10.0;
  Capture cap;
  const RunMetrics m = metrics_of(j, nullptr, &cap);
  for (const StepInfo& s : cap.steps)
    for (int i = 0; i < 3; ++i) ASSERT_EQ(s.tau_d[i], s.tau_d_lumped[i]) << s.t;  // == : +0 and -0 alike
  EXPECT_EQ(m[Metric::dist_rms_error_u], m[Metric::dist_rms_error_ext_u]);
  EXPECT_EQ(m[Metric::dist_rms_error_v], m[Metric::dist_rms_error_ext_v]);
  EXPECT_EQ(m[Metric::dist_rms_error_r], m[Metric::dist_rms_error_ext_r]);
}

TEST(LumpedDisturbance, DampingErrorInSurgeAddsExactlyTheDampingDifferenceTimesU) {
  // Plant d11 = 1.2 d11_nominal: the nominal model misses (d11_n - d11_p) u in
  // surge and nothing else. The ideal observer returns the external tau_d, so
  // its lumped surge error is -(d11_n - d11_p) u and the others vanish.
  json j = test::with(test::paper_scenario("paper_straight"),
                      {"model_error.d11=0.2", "observer.type=ideal", "simulation.t_final=10",
                       "simulation.output_interval=0.001"});
  const Scenario sc = build_scenario(j);
  const double dd11 = sc.nominal.d11 - sc.vessel.d11;
  ASSERT_NE(dd11, 0.0);
  Capture cap;
  const RunMetrics m = metrics_of(j, nullptr, &cap);
  ASSERT_EQ(cap.samples.size(), cap.steps.size());  // output every step: the same nodes
  double int_u2 = 0;
  for (std::size_t k = 0; k < cap.steps.size(); ++k) {
    const StepInfo& s = cap.steps[k];
    const double u = cap.samples[k].x.nu[0];
    ASSERT_EQ(cap.samples[k].t, s.t);
    EXPECT_NEAR(s.tau_d_lumped[0] - s.tau_d[0], dd11 * u, 1e-9 * std::fabs(dd11 * u) + 1e-9) << s.t;
    EXPECT_EQ(s.tau_d_lumped[1], s.tau_d[1]);
    EXPECT_EQ(s.tau_d_lumped[2], s.tau_d[2]);
    if (k > 0) {
      const double up = cap.samples[k - 1].x.nu[0];
      int_u2 += 0.5 * (s.t - cap.steps[k - 1].t) * (up * up + u * u);
    }
  }
  const double T = cap.steps.back().t;
  EXPECT_EQ(m[Metric::dist_rms_error_ext_u], 0.0);
  EXPECT_EQ(m[Metric::dist_rms_error_v], 0.0);
  EXPECT_EQ(m[Metric::dist_rms_error_r], 0.0);
  EXPECT_LT(rel(m[Metric::dist_rms_error_u], std::fabs(dd11) * std::sqrt(int_u2 / T)), 1e-9);
}

TEST(LumpedDisturbance, NominalModelReproducesThePlantAccelerationWithEveryCoefficientPerturbed) {
  // The first form, tau_lumped = M_n nu' + C_n(nu) nu + D_n nu - tau, with nu'
  // from the perturbed plant's eq. 3 evaluated here on the recorded state, input
  // and disturbance (the code evaluates the second form, tau_d + differences).
  json j = test::with(test::paper_scenario("paper_straight"),
                      {"model_error.m11=0.15", "model_error.m22=-0.1", "model_error.m33=0.2", "model_error.d11=-0.2",
                       "model_error.d22=0.1", "model_error.d33=0.15", "simulation.t_final=10",
                       "simulation.output_interval=0.001"});
  const Scenario sc = build_scenario(j);
  const VesselParams &n = sc.nominal, &p = sc.vessel;
  ASSERT_NE(n.m22, p.m22);
  Capture cap;
  metrics_of(j, nullptr, &cap);
  ASSERT_EQ(cap.samples.size(), cap.steps.size());
  double worst = 0, largest_model_term = 0;
  for (std::size_t k = 0; k < cap.samples.size(); ++k) {
    const Sample& s = cap.samples[k];
    const double u = s.x.nu[0], v = s.x.nu[1], r = s.x.nu[2];
    const Vec3 tau = s.tau, td = s.tau_d;
    const Vec3 nu_dot((p.m22 * v * r - p.d11 * u + tau[0] + td[0]) / p.m11,
                      (-p.m11 * u * r - p.d22 * v + td[1]) / p.m22,
                      ((p.m11 - p.m22) * u * v - p.d33 * r + tau[2] + td[2]) / p.m33);
    const Vec3 expect(n.m11 * nu_dot[0] - n.m22 * v * r + n.d11 * u - tau[0],
                      n.m22 * nu_dot[1] + n.m11 * u * r + n.d22 * v,
                      n.m33 * nu_dot[2] + (n.m22 - n.m11) * u * v + n.d33 * r - tau[2]);
    const Vec3 scale(n.m11 * std::fabs(nu_dot[0]) + n.m22 * std::fabs(v * r) + n.d11 * std::fabs(u) + std::fabs(tau[0]),
                     n.m22 * std::fabs(nu_dot[1]) + n.m11 * std::fabs(u * r) + n.d22 * std::fabs(v),
                     n.m33 * std::fabs(nu_dot[2]) + std::fabs((n.m22 - n.m11) * u * v) + n.d33 * std::fabs(r) +
                         std::fabs(tau[2]));
    const Vec3 got = cap.steps[k].tau_d_lumped;
    for (int i = 0; i < 3; ++i) {
      worst = std::max(worst, std::fabs(got[i] - expect[i]) / (scale[i] + 1.0));
      largest_model_term = std::max(largest_model_term, std::fabs(got[i] - td[i]) / (scale[i] + 1.0));
    }
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_GT(largest_model_term, 1e-2);  // the model error matters here
}

// --- guarded-b count, steady RMS of an early end, wall time ------------------------

// The count is the number of accepted steps whose start node hit the guard:
// every node but the last.
void expect_guard_count_is_step_starts(const std::vector<std::string>& sets, const std::string& label) {
  json j = test::with(test::paper_scenario("paper_straight"), sets);
  j["simulation"]["t_final"] = 10.0;
  j["controller"]["b_min"] = 1.5e6;  // |b| = |m22 alpha_u - m11 u| crosses 1.5e6 here (35 % of rk4 steps)
  RunStatus st;
  Capture cap;
  metrics_of(j, &st, &cap);
  ASSERT_EQ(cap.steps.size(), static_cast<std::size_t>(st.steps) + 1) << label;
  long guarded = 0;
  for (std::size_t k = 0; k + 1 < cap.steps.size(); ++k) guarded += cap.steps[k].b_guarded;
  EXPECT_GT(guarded, 0) << label;
  EXPECT_LT(guarded, st.steps) << label;
  EXPECT_EQ(st.b_guarded_steps, guarded) << label;
}

TEST(GuardedSteps, OneDefinitionForRk4Dp5AndSampledData) {
  expect_guard_count_is_step_starts({}, "rk4");
  expect_guard_count_is_step_starts({"simulation.integrator=dp5"}, "dp5");
  expect_guard_count_is_step_starts({"simulation.control_period=0.02"}, "sampled data");
}

TEST(RunMetrics, DivergenceBeforeTheSteadyWindowGivesNullSteadyRms) {
  // A divergence bound the vessel leaves within seconds: x starts at -50 m.
  json j = test::with(test::paper_scenario("paper_straight"), {"simulation.divergence_bound=60"});
  const RunOutcome r = run_in_memory(build_scenario(j));
  ASSERT_TRUE(r.status.diverged);
  ASSERT_LT(r.status.diverged_time, 75.0);
  EXPECT_TRUE(std::isnan(r.metrics[Metric::rms_ep_steady]));
  EXPECT_TRUE(r.metrics_json["rms_ep_steady"].is_null());
  EXPECT_TRUE(std::isfinite(r.metrics[Metric::rms_ep]));
}

struct SlowSink final : SampleSink {
  void on_sample(const Sample&) override { std::this_thread::sleep_for(std::chrono::milliseconds(2)); }
};

TEST(RunMetrics, WallTimeExcludesTheTimeSpentInOutputSinks) {
  json j = test::paper_scenario("paper_straight");
  j["simulation"]["t_final"] = 1.0;
  const Scenario s = build_scenario(j);
  SlowSink slow;
  const auto t0 = std::chrono::steady_clock::now();
  const RunStatus st = run_simulation(s, slow);
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(st.samples, 101);
  EXPECT_GT(total, 0.2);              // 101 samples x 2 ms of "writing"
  EXPECT_LT(st.wall_seconds, 0.1 * total);
}

}  // namespace
}  // namespace usv
