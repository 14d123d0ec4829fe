// The sea physics in the closed loop: a probe controller (test-only: it
// commands a given tau and records the state it is shown) checks that the
// controller sees the measurement while the record holds the truth, that the
// noise it sees has the keys' mean and variance and the same bits at any thread
// count, that an unactuated vessel drifts to the current's velocity, that the
// applied input follows the lag and the rate limit in the continuous-time and
// the sampled-data loop, and that the fused stage path equals the node path.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <memory>
#include <thread>
#include <vector>

#include "analysis/metrics.hpp"
#include "experiments/sim/closed_loop.hpp"
#include "experiments/sim/simulation.hpp"

namespace usv {
namespace {

class ProbeController final : public Controller {
 public:
  explicit ProbeController(std::function<Vec3(double)> command) : command_(std::move(command)) {}
  int state_size() const override { return 0; }
  void init_state(const VesselState&, const RefPoint&, double*) const override {}
  Vec3 compute(double t, const VesselState& x, const RefPoint&, const DisturbanceEstimate&, const double*, double*,
               ControlDiagnostics&) const override {
    seen.push_back({t, x});  // nodes only: the stages call compute_stage
    return command_(t);
  }
  Vec3 compute_stage(double t, const VesselState&, const RefPoint&, const DisturbanceEstimate&, const double*,
                     double*) const override {
    return command_(t);
  }
  json to_json() const override { return {{"type", "probe"}}; }
  struct Seen {
    double t;
    VesselState x;
  };
  mutable std::vector<Seen> seen;

 private:
  std::function<Vec3(double)> command_;
};

struct Recorder final : SampleSink {
  std::vector<Sample> samples;
  void on_sample(const Sample& s) override { samples.push_back(s); }
};

Scenario probe_scenario(json j, std::function<Vec3(double)> command, std::shared_ptr<ProbeController>* probe) {
  j["observer"] = {{"type", "none"}};
  Scenario s = build_scenario(j);
  auto p = std::make_shared<ProbeController>(std::move(command));
  s.controller = p;
  if (probe) *probe = p;
  return s;
}

json base(double t_final, double dt, double output_interval) {
  return {{"simulation", {{"t_final", t_final}, {"dt", dt}, {"output_interval", output_interval}}},
          {"initial", {{"eta", {0.0, 0.0, 0.3}}, {"nu", {2.0, 0.1, 0.01}}}}};
}

TEST(SeaPhysicsLoop, ControllerSeesTheMeasurementWithTheKeysStatisticsAndTheRecordTheTruth) {
  json j = base(20.0, 0.01, 0.01);
  j["sensors"] = {{"position_std", 1.5}, {"heading_std", 0.0035}, {"velocity_std", 0.05}, {"rate_std", 0.002}};
  std::shared_ptr<ProbeController> probe;
  const Scenario s = probe_scenario(j, [](double) { return Vec3(1e4, 0, 1e5); }, &probe);
  Recorder rec;
  ASSERT_FALSE(run_simulation(s, rec).diverged);
  // Every node is an output instant; the sample period is dt: one noise sample per node.
  ASSERT_EQ(probe->seen.size(), rec.samples.size());
  const double sd[6] = {1.5, 1.5, 0.0035, 0.05, 0.05, 0.002};
  const auto n = static_cast<double>(rec.samples.size());
  double s1[6] = {}, s2[6] = {};
  for (std::size_t k = 0; k < rec.samples.size(); ++k) {
    ASSERT_EQ(probe->seen[k].t, rec.samples[k].t);
    const VesselState &y = probe->seen[k].x, &x = rec.samples[k].x;
    const double e[6] = {y.eta[0] - x.eta[0], y.eta[1] - x.eta[1], y.eta[2] - x.eta[2],
                         y.nu[0] - x.nu[0],   y.nu[1] - x.nu[1],   y.nu[2] - x.nu[2]};
    for (int i = 0; i < 6; ++i) {
      s1[i] += e[i];
      s2[i] += e[i] * e[i];
    }
  }
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(s1[i] / n, 0.0, 4 * sd[i] / std::sqrt(n)) << i;
    EXPECT_NEAR(s2[i] / n, sd[i] * sd[i], 4 * sd[i] * sd[i] * std::sqrt(2.0 / n)) << i;
  }
}

TEST(SeaPhysicsLoop, NoiseSeenIsTheSameBitsInParallelRuns) {
  json j = base(5.0, 0.01, 0.01);
  j["sensors"] = {{"position_std", 1.0}, {"rate_std", 0.01}, {"sample_period", 0.05}};
  j["simulation"]["seed"] = 77;
  auto run = [&](std::vector<ProbeController::Seen>& out) {
    std::shared_ptr<ProbeController> probe;
    const Scenario s = probe_scenario(j, [](double t) { return Vec3(1e4 * t, 0, 0); }, &probe);
    SampleSink none;
    run_simulation(s, none);
    out = probe->seen;
  };
  std::vector<ProbeController::Seen> serial, a, b;
  run(serial);
  std::thread ta([&] { run(a); }), tb([&] { run(b); });
  ta.join();
  tb.join();
  ASSERT_EQ(serial.size(), a.size());
  ASSERT_EQ(serial.size(), b.size());
  for (std::size_t k = 0; k < serial.size(); ++k) {
    EXPECT_EQ(std::memcmp(&serial[k].x.eta, &a[k].x.eta, sizeof(Vec3)), 0) << k;
    EXPECT_EQ(std::memcmp(&serial[k].x.nu, &b[k].x.nu, sizeof(Vec3)), 0) << k;
  }
}

TEST(SeaPhysicsLoop, UnactuatedVesselDriftsWithTheCurrent) {
  json j = base(300.0, 0.01, 1.0);
  j["current"] = {{"type", "constant"}, {"speed", 0.7}, {"direction", -2.0}};
  const Scenario s = probe_scenario(j, [](double) { return Vec3::Zero(); }, nullptr);
  Recorder rec;
  ASSERT_FALSE(run_simulation(s, rec).diverged);
  const VesselState& x = rec.samples.back().x;
  const double c = std::cos(x.eta[2]), sn = std::sin(x.eta[2]);
  // nu_r decays with the time constants m/d <= 7.9 s: after 300 s below 1e-12 of the start.
  EXPECT_NEAR(x.nu[0] * c - x.nu[1] * sn, 0.7 * std::cos(-2.0), 1e-9);
  EXPECT_NEAR(x.nu[0] * sn + x.nu[1] * c, 0.7 * std::sin(-2.0), 1e-9);
  EXPECT_NEAR(x.nu[2], 0.0, 1e-12);
}

// The applied surge force under a step command of 1e5 N from t = 0, lag T = 2 s.
void expect_lag_step(double control_period, double tol) {
  json j = base(10.0, 0.01, 0.5);
  j["vessel"] = {{"actuator_time_constant", 2.0}};
  if (control_period > 0) j["simulation"]["control_period"] = control_period;
  const Scenario s = probe_scenario(j, [](double) { return Vec3(1e5, 0, -3e5); }, nullptr);
  Recorder rec;
  ASSERT_FALSE(run_simulation(s, rec).diverged);
  for (const Sample& smp : rec.samples) {
    const double f = -std::expm1(-smp.t / 2.0);
    EXPECT_NEAR(smp.tau[0], 1e5 * f, tol * 1e5) << smp.t;
    EXPECT_NEAR(smp.tau[2], -3e5 * f, tol * 3e5) << smp.t;
    EXPECT_EQ(smp.tau_cmd[0], 1e5);
  }
}

TEST(SeaPhysicsLoop, AppliedInputIsTheLagsStepResponseInBothLoops) {
  expect_lag_step(0.0, 1e-9);  // RK4 with dt = 0.01 on T = 2: error ~ (dt/T)^4 t / 120
  expect_lag_step(0.1, 1e-13);  // the exact form under the held command
}

TEST(SeaPhysicsLoop, RampFasterThanTheRateLimitIsAppliedAtTheLimitAndCounted) {
  // Command 2e5 t N; limit 5e4 N/s (pure rate limiter, T = 0): applied = 5e4 t once the
  // command leads by more than R dt; the rate limit is active over the whole run.
  json j = base(4.0, 0.001, 0.5);
  j["vessel"] = {{"tau_u_rate_max", 5e4}};
  const Scenario s = probe_scenario(j, [](double t) { return Vec3(2e5 * t, 0, 0); }, nullptr);
  Recorder rec;
  MetricsAccumulator metrics(1.0, 3.0);
  SinkFanout fan({&rec, &metrics});
  const RunStatus st = run_simulation(s, fan);
  ASSERT_FALSE(st.diverged);
  ASSERT_EQ(rec.samples.size(), 9u);
  for (std::size_t k = 2; k < rec.samples.size(); ++k) {
    const Sample &a = rec.samples[k - 1], &b = rec.samples[k];
    EXPECT_NEAR((b.tau[0] - a.tau[0]) / (b.t - a.t), 5e4, 1e-6) << b.t;
    EXPECT_GT(b.tau_cmd[0], b.tau[0]);
  }
  // Active from the first step on: the command's lead 1.5e5 t exceeds R dt = 50 N from t = 3.3e-4 s.
  EXPECT_NEAR(metrics.result(st)[Metric::rate_saturated_fraction], 1.0, 1e-3);
  EXPECT_EQ(metrics.result(st)[Metric::saturated_fraction], 0.0);
}

TEST(SeaPhysicsLoop, FusedStageEqualsTheNodePathWithEveryFeatureOn) {
  json j = base(10.0, 0.01, 0.01);
  j["vessel"] = {{"tau_u_max", 3e5}, {"tau_r_max", 2e6}, {"tau_u_rate_max", 1e5}, {"tau_r_rate_max", 4e5},
                 {"actuator_time_constant", 0.5}};
  j["current"] = {{"type", "gauss_markov"}, {"speed", 0.5}, {"direction", 1.0}};
  j["sensors"] = {{"position_std", 1.5}, {"heading_std", 0.0035}};
  const Scenario s = build_scenario(j);  // binn_ntsm with neso
  const ClosedLoop loop(s);
  ASSERT_EQ(loop.size(), 6 + s.controller->state_size() + s.observer->state_size() + 2);
  StateVec x = loop.initial_state();
  for (int i = 0; i < x.size(); ++i) x[i] += 0.1 * (i + 1);
  for (double t : {0.0, 0.013, 3.7}) {
    const TimeInputs in = loop.time_inputs(t);
    StateVec fused(loop.size()), node(loop.size());
    loop.derivative(in, x, fused);
    Sample rec;
    StepInfo info;
    loop.derivative(in, x, node, &rec, &info);
    EXPECT_EQ(std::memcmp(fused.data(), node.data(), sizeof(double) * loop.size()), 0) << t;
    EXPECT_NE(rec.tau_cmd, rec.tau);  // the actuator's state is not the command
  }
}

}  // namespace
}  // namespace usv

namespace usv {
namespace {

TEST(SeaPhysicsLoop, ActuatorStatesAndEveryFeatureTakeTheOneRk4Path) {
  json j = base(0.2, 1e-3, 0.1);
  j["vessel"] = {{"tau_u_rate_max", 1e5}, {"tau_r_rate_max", 4e5}, {"actuator_time_constant", 0.5}};
  j["current"] = {{"type", "constant"}, {"speed", 0.5}, {"direction", 1.0}};
  j["sensors"] = {{"position_std", 1.5}};
  const Scenario s = build_scenario(j);
  ASSERT_EQ(ClosedLoop(s).size(), 6 + s.controller->state_size() + s.observer->state_size() + 2);
  SampleSink none;
  LoopPath path = LoopPath::stepper_interface;
  const RunStatus st = run_simulation(s, none, {}, path);
  EXPECT_EQ(path, LoopPath::rk4_inlined);
  EXPECT_EQ(st.steps, 200);
}

}  // namespace
}  // namespace usv
