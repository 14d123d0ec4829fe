// experiments/sim/scenario.*: the paper scenarios run to the end, the resolved
// scenario is a fixed point that reproduces the run bit for bit, and --set
// overrides (apply_overrides) reach the code.
#include <gtest/gtest.h>

#include <cstring>

#include "experiments/run/run.hpp"
#include "experiments/sim/simulation.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

struct AllSamples final : SampleSink {
  std::vector<Sample> s;
  void on_sample(const Sample& x) override { s.push_back(x); }
};

// Bitwise equality of doubles (NaN == NaN, -0 != +0): "bit-identical".
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(const Vec3& a, const Vec3& b) {
  return same_bits(a[0], b[0]) && same_bits(a[1], b[1]) && same_bits(a[2], b[2]);
}

// Compares every recorded field of two runs; returns the first difference.
std::string first_difference(const std::vector<Sample>& a, const std::vector<Sample>& b) {
  if (a.size() != b.size()) return "sample count " + std::to_string(a.size()) + " vs " + std::to_string(b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Sample &p = a[i], &q = b[i];
    const bool ok = same_bits(p.t, q.t) && same_bits(p.x.eta, q.x.eta) && same_bits(p.x.nu, q.x.nu) &&
                    same_bits(p.ref.xd, q.ref.xd) && same_bits(p.ref.yd, q.ref.yd) && same_bits(p.tau, q.tau) &&
                    same_bits(p.tau_cmd, q.tau_cmd) && same_bits(p.tau_d, q.tau_d) &&
                    same_bits(p.tau_d_hat, q.tau_d_hat) && std::memcmp(p.diag.value.data(), q.diag.value.data(), sizeof p.diag.value) == 0 &&
                    p.saturated == q.saturated && p.has_state_estimate == q.has_state_estimate &&
                    same_bits(p.eta_hat, q.eta_hat) && same_bits(p.nu_hat, q.nu_hat);
    if (!ok) return "sample " + std::to_string(i) + " (t = " + std::to_string(p.t) + ")";
  }
  return "";
}

std::vector<Sample> run_samples(const Scenario& s, RunStatus* st = nullptr) {
  AllSamples sink;
  const RunStatus r = run_simulation(s, sink);
  if (st) *st = r;
  return std::move(sink.s);
}

void expect_runs_to_end_and_round_trips(const std::string& name, double t_final, long samples) {
  const json j = test::paper_scenario(name);
  const Scenario s = build_scenario(j);
  AllSamples all;
  MetricsAccumulator acc(s.metrics.settling_band, (1.0 - s.metrics.steady_fraction) * s.sim.t_final);
  SinkFanout both({&all, &acc});
  const RunStatus st = run_simulation(s, both);
  const RunMetrics m = acc.result(st);
  const json mj = metrics_json(m, st, s.metrics.settling_band, s.metrics.velocity_band);
  EXPECT_FALSE(st.diverged) << st.diverged_reason;
  EXPECT_FALSE(mj["diverged"].get<bool>());
  EXPECT_TRUE(mj["diverged_time"].is_null());
  EXPECT_EQ(st.t_end, t_final);
  EXPECT_EQ(mj["t_end"].get<double>(), t_final);
  EXPECT_EQ(st.samples, samples);
  EXPECT_EQ(st.steps, std::lround(t_final / 1e-3));
  EXPECT_TRUE(std::isfinite(m[Metric::iae]));
  EXPECT_TRUE(std::isfinite(m[Metric::final_ep]));
  const auto& a = all.s;
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a.back().t, t_final);

  // resolved() is a fixed point...
  const json res = s.resolved();
  const Scenario s2 = build_scenario(res);
  EXPECT_EQ(s2.resolved(), res) << "resolved(resolved) != resolved:\n" << s2.resolved().dump(1) << "\nvs\n"
                                << res.dump(1);
  // ... also through text (what scenario.json stores; the CLI test reruns from it).
  EXPECT_EQ(build_scenario(json::parse(res.dump(2))).resolved(), res);
  // ... and it reproduces the run bit for bit.
  EXPECT_EQ(first_difference(a, run_samples(s2)), "");
}

TEST(PaperScenarios, StraightRunsToEndAndResolvedScenarioReproducesItBitForBit) {
  expect_runs_to_end_and_round_trips("paper_straight", 100.0, 10001);
}

TEST(PaperScenarios, CircleRunsToEndAndResolvedScenarioReproducesItBitForBit) {
  expect_runs_to_end_and_round_trips("paper_circle", 200.0, 20001);
}

TEST(PaperScenarios, ResolvedScenarioFillsEveryDefaultAndKeepsThePaperValues) {
  const json res = build_scenario(test::paper_scenario("paper_straight")).resolved();
  for (const char* sec : {"vessel", "model_error", "reference", "disturbance", "initial", "guidance", "controller",
                          "observer", "simulation", "metrics"})
    EXPECT_TRUE(res.contains(sec)) << sec;
  EXPECT_EQ(res["controller"]["type"], "binn_ntsm");
  EXPECT_EQ(res["controller"]["lambda1"].get<double>(), 3e4);
  EXPECT_EQ(res["controller"]["derivatives"], "binn");
  EXPECT_EQ(res["guidance"], json({{"k1", 1.3}, {"k2", 1.3}, {"D", 5.0}, {"eq38_cross_gains", "corrected"}}));
  for (const char* key : {"k1", "k2", "D", "eq38_cross_gains"})  // no override in paper_straight
    EXPECT_FALSE(res["controller"].contains(key)) << key;
  EXPECT_TRUE(res["controller"].contains("eq42_coefficient"));
  EXPECT_EQ(res["observer"]["type"], "neso");
  EXPECT_EQ(res["observer"]["init"], "measured");
  EXPECT_EQ(res["observer"]["tau_d_hat_form"], "corrected");
  EXPECT_EQ(res["simulation"]["integrator"], "rk4");
  EXPECT_EQ(res["simulation"]["seed"].get<std::uint64_t>(), 0u);
  EXPECT_TRUE(res["vessel"]["tau_u_max"].is_null());
  EXPECT_EQ(res["initial"]["eta"], json({-50.0, 20.0, 0.0}));
  EXPECT_EQ(res["reference"]["type"], "straight");
  EXPECT_EQ(res["disturbance"]["tau_dr"]["scale"].get<double>(), 1e4);
}

TEST(PaperScenarios, EmptyScenarioBuildsFromDocumentedDefaultsAndRoundTrips) {
  const Scenario s = build_scenario(json::object());
  const json res = s.resolved();
  EXPECT_EQ(build_scenario(res).resolved(), res);
  EXPECT_EQ(s.sim.t_final, 100.0);
  EXPECT_EQ(s.sim.dt, 1e-3);
}

TEST(Overrides, Lambda2ChangeChangesTheTrajectory) {
  const json base = test::with(test::paper_scenario("paper_straight"), {"simulation.t_final=5"});
  const Scenario s0 = build_scenario(base);
  const Scenario s1 = build_scenario(test::with(base, {"controller.lambda2=4e4"}));
  EXPECT_EQ(s1.resolved()["controller"]["lambda2"].get<double>(), 4e4);
  const auto a = run_samples(s0), b = run_samples(s1);
  ASSERT_EQ(a.size(), b.size());
  double max_dpsi = 0;
  for (std::size_t i = 0; i < a.size(); ++i) max_dpsi = std::max(max_dpsi, std::fabs(a[i].x.eta[2] - b[i].x.eta[2]));
  EXPECT_GT(max_dpsi, 1e-6);
  // Setting the same value again changes nothing.
  const Scenario s2 = build_scenario(test::with(base, {"controller.lambda2=2e4"}));
  EXPECT_EQ(first_difference(a, run_samples(s2)), "");
}

TEST(Overrides, ObserverTypeIdealReplacesTheNesoSectionAndRuns) {
  const json j = test::with(test::paper_scenario("paper_straight"), {"observer.type=ideal", "simulation.t_final=5"});
  EXPECT_EQ(j["observer"], json({{"type", "ideal"}}));  // the NESO gains are gone with the old type
  const Scenario s = build_scenario(j);
  EXPECT_EQ(s.resolved()["observer"]["type"], "ideal");
  const RunOutcome r = run_in_memory(s);
  EXPECT_FALSE(r.status.diverged);
  EXPECT_EQ(r.status.t_end, 5.0);
  EXPECT_EQ(r.metrics[Metric::dist_rms_error_ext_u], 0.0);
  EXPECT_EQ(r.metrics[Metric::dist_rms_error_ext_v], 0.0);
  EXPECT_EQ(r.metrics[Metric::dist_rms_error_ext_r], 0.0);
}

TEST(Overrides, TypeChangeAppliesBeforeOtherKeysOfTheSameSectionInAnyOrder) {
  const json j = test::with(test::paper_scenario("paper_straight"),
                            {"observer.fal_delta=0.02", "observer.type=neso", "observer.init=zero"});
  const Scenario s = build_scenario(j);
  EXPECT_EQ(s.resolved()["observer"]["fal_delta"].get<double>(), 0.02);
  EXPECT_EQ(s.resolved()["observer"]["init"], "zero");
}

TEST(Overrides, OutputInterval01Gives1001SamplesOnPaperStraight) {
  const Scenario s = build_scenario(test::with(test::paper_scenario("paper_straight"),
                                               {"simulation.output_interval=0.1"}));
  RunStatus st;
  const auto a = run_samples(s, &st);
  EXPECT_EQ(a.size(), 1001u);
  EXPECT_EQ(st.samples, 1001);
  ASSERT_EQ(a.size(), 1001u);
  EXPECT_EQ(a.front().t, 0.0);
  EXPECT_NEAR(a[1].t, 0.1, 1e-12);
  EXPECT_EQ(a.back().t, 100.0);
}

TEST(Overrides, ArrayIndexPathSetsOneEntryOfInitialEta) {
  const json j = test::with(test::paper_scenario("paper_straight"), {"initial.eta.0=-40", "simulation.t_final=1"});
  EXPECT_EQ(j["initial"]["eta"], json({-40, 20, 0}));
  const Scenario s = build_scenario(j);
  EXPECT_EQ(s.initial.eta, Vec3(-40, 20, 0));
  const auto a = run_samples(s);
  EXPECT_EQ(a.front().x.eta[0], -40.0);
  EXPECT_EQ(a.front().x.eta[1], 20.0);
}

TEST(Overrides, ValueParsingTakesJsonElseBareString) {
  json j = test::paper_scenario("paper_straight");
  apply_override(j, "simulation.integrator=dp5");
  apply_override(j, "observer.gamma1=[1,2,3]");
  apply_override(j, "vessel.tau_u_max=null");
  apply_override(j, "simulation.dt=2e-3");
  EXPECT_EQ(j["simulation"]["integrator"], "dp5");
  EXPECT_EQ(j["observer"]["gamma1"], json({1, 2, 3}));
  EXPECT_TRUE(j["vessel"]["tau_u_max"].is_null());
  EXPECT_EQ(j["simulation"]["dt"].get<double>(), 2e-3);
}

std::string input_error(const json& j) {
  try {
    build_scenario(j);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string override_error(const std::string& set) {
  json j = test::paper_scenario("paper_straight");
  try {
    apply_overrides(j, {set});
  } catch (const InputError& e) {
    return e.what();
  }
  return input_error(j);
}

TEST(Overrides, UnknownPathIsAnErrorNamingTheKey) {
  EXPECT_NE(override_error("controller.lambda3=1").find("controller.lambda3"), std::string::npos);
  EXPECT_NE(override_error("simulaton.dt=1").find("simulaton"), std::string::npos);
  EXPECT_NE(override_error("observer.gamma4=[1,1,1]").find("observer.gamma4"), std::string::npos);
  EXPECT_NE(override_error("disturbance.tau_du.scal=3").find("disturbance.tau_du.scal"), std::string::npos);
  EXPECT_NE(override_error("initial.eta.3=1").find("initial.eta.3"), std::string::npos);
  EXPECT_NE(override_error("initial.eta.x=1").find("initial.eta.x"), std::string::npos);
  EXPECT_NE(override_error("vessel.m11.a=1").find("vessel.m11.a"), std::string::npos);
  EXPECT_NE(override_error("controller..k1=1").find("controller..k1"), std::string::npos);
  EXPECT_NE(override_error("novalue").find("key=value"), std::string::npos);
}

TEST(ScenarioValidation, WrongTypesAndNonPhysicalValuesNameTheKey) {
  const json base = test::paper_scenario("paper_straight");
  struct Case { const char* set; const char* key; };
  const Case cases[] = {
      {"controller.k1=\"fast\"", "controller.k1"},
      {"vessel.m11=0", "vessel.m11"},
      {"vessel.d22=-1", "vessel.d22"},
      {"simulation.dt=0", "simulation.dt"},
      {"simulation.t_final=-1", "simulation.t_final"},
      {"controller.p1=4", "controller.p1"},
      {"controller.p1=3", "controller.p1"},  // p1 = 3 = q1: not p > q
      {"controller.q2=1.5", "controller.q2"},
      {"observer.alpha2=[0.3,1.2,0.2]", "observer.alpha2"},
      {"observer.gamma1=[1,2]", "observer.gamma1"},
      {"controller.type=pid", "pid"},
      {"simulation.integrator=euler", "simulation.integrator"},
      {"simulation.output_interval=0.0015", "simulation.output_interval"},
      {"simulation.seed=-1", "simulation.seed"},
      {"vessel.tau_u_max=0", "vessel.tau_u_max"},
  };
  for (const auto& c : cases) {
    const std::string msg = input_error(test::with(base, {c.set}));
    EXPECT_NE(msg.find(c.key), std::string::npos) << c.set << " -> \"" << msg << "\"";
  }
  EXPECT_NE(input_error(test::with(base, {"controller.p1=3", "controller.q1=5"})).find("controller.p1"),
            std::string::npos);
}

// LIBRARY BUG (core/params.cpp, ParamReader::operator()(const char*, int&), line 46):
// a JSON integer outside the range of int is narrowed by j->get<int>() without a
// range check, so "p1": 10000000001 silently becomes p1 = 1410065409 (odd, > q1),
// passes validation and is written back into the resolved scenario. The float
// branch of the same function does check (|d| < 1e9). Expected: InputError
// "controller.p1: must be an integer ..." naming the key. Fails until fixed.
TEST(ScenarioValidation, IntegerOutsideIntRangeIsRejectedNotSilentlyWrapped) {
  const json base = test::paper_scenario("paper_straight");
  const std::string msg = input_error(test::with(base, {"controller.p1=10000000001"}));
  EXPECT_NE(msg.find("controller.p1"), std::string::npos)
      << "accepted; resolved p1 = "
      << (msg.empty() ? build_scenario(test::with(base, {"controller.p1=10000000001"})).resolved()["controller"]["p1"].dump()
                      : msg);
}

}  // namespace
}  // namespace usv
