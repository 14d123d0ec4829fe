// Hostile suites of `usvbench benchmark` (docs/benchmark.md): held-out draws that are the
// same runs as training draws (or as each other) when nothing consumes the seed, a key both
// fixed and tuned, huge sizes, names that collide in case, the exact key of a bad horizon and
// a string seed. The hostile runs are in benchmark_run_defects_test.cpp.
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <thread>

#include "benchmark_defects_suite.hpp"
#include "benchmark_fixture.hpp"
#include "cli_process.hpp"
#include "core/interrupt.hpp"
#include "core/json_file.hpp"
#include "disturbances/disturbance.hpp"
#include "experiments/benchmark/analysis.hpp"
#include "experiments/benchmark/benchmark.hpp"
#include "experiments/benchmark/suite_read.hpp"
#include "experiments/sim/scenario.hpp"
#include "hardening_util.hpp"
#include "temp_dir_test.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

using test::Defects;
using test::tiny_suite;

namespace fs = std::filesystem;

std::string error_of(const json& j, const SuiteOverrides& o = {}) {
  try {
    suite_from_json(j, "", o);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}


TEST(BenchmarkHeldOut, DrawsThatDoNotVaryAreRefusedNamingTheTask) {
  const std::string m = error_of(tiny_suite(false));
  EXPECT_HAS(m, "tasks.0 (straight) held-out draw 0");
  EXPECT_HAS(m, "held-out draws equal training draws");
  EXPECT_HAS(m, "consumes simulation.seed");
  EXPECT_NO_THROW(suite_from_json(tiny_suite(true), ""));  // a continuous variable: every draw differs
  // Something random: the seed makes draws that differ only in simulation.seed different runs.
  json j = tiny_suite(false);
  j["tasks"][0]["set"]["sensors.position_std"] = 0.1;
  EXPECT_NO_THROW(suite_from_json(j, ""));
}

// seed_consumed on resolved scenarios: the random disturbance types, a Gauss-Markov current with a
// spread, sensor noise; not the deterministic eq. 49 disturbance nor a constant current.
TEST(BenchmarkHeldOut, ExactlyTheRandomSectionsConsumeTheSeed) {
  using benchmark_detail::seed_consumed;
  const json base = build_scenario(test::paper_scenario("paper_straight")).resolved();
  EXPECT_FALSE(seed_consumed(base));
  auto with = [&](const std::string& key, const json& v) {
    json j = base;
    json_set(j, key, v, "test");
    return build_scenario(j).resolved();
  };
  EXPECT_FALSE(seed_consumed(with("disturbance", {{"type", "none"}})));
  EXPECT_TRUE(seed_consumed(with("disturbance", {{"type", "gauss_markov"}})));
  EXPECT_TRUE(seed_consumed(with("disturbance", {{"type", "random_sinusoids"}})));
  EXPECT_TRUE(seed_consumed(with("disturbance", {{"type", "wave_spectrum"}})));
  // Random families that draw nothing: no sigma, no terms (they ran as identical copies).
  EXPECT_FALSE(seed_consumed(with("disturbance", {{"type", "gauss_markov"}, {"sigma", {0, 0, 0}}})));
  EXPECT_TRUE(seed_consumed(with("disturbance", {{"type", "gauss_markov"}, {"sigma", {0, 1e3, 0}}})));
  json none_drawn = {{"type", "random_sinusoids"}};
  for (const char* ch : {"tau_du", "tau_dv", "tau_dr"}) none_drawn[ch] = {{"count", 0}};
  EXPECT_FALSE(seed_consumed(with("disturbance", none_drawn)));
  none_drawn["tau_dv"]["count"] = 2;
  EXPECT_TRUE(seed_consumed(with("disturbance", none_drawn)));
  EXPECT_FALSE(seed_consumed(with("current", {{"type", "constant"}, {"speed", 0.5}})));
  EXPECT_TRUE(seed_consumed(with("current", {{"type", "gauss_markov"}})));
  EXPECT_FALSE(seed_consumed(with("current", {{"type", "gauss_markov"}, {"speed_std", 0}, {"direction_std", 0}})));
  EXPECT_TRUE(seed_consumed(with("sensors.heading_std", 0.01)));
}

TEST(BenchmarkHeldOut, DuplicatedHeldOutDrawsOfOneTaskAreRefused) {
  const json sc = build_scenario(test::paper_scenario("paper_straight")).resolved();
  auto draw = [&](double x0, std::uint64_t seed) {
    RunDraw d;
    d.seed = seed;
    d.scenario = sc;
    d.scenario["initial"]["eta"][0] = x0;
    d.scenario["simulation"]["seed"] = seed;
    return d;
  };
  SuiteTask t;
  t.name = "straight";
  t.scenario = sc;
  t.train = {draw(-50, 1)};
  t.heldout = {draw(-40, 2), draw(-30, 3), draw(-40, 4)};
  std::string m;
  try {
    benchmark_detail::check_disjoint({t});
  } catch (const InputError& e) {
    m = e.what();
  }
  EXPECT_HAS(m, "tasks.0 (straight) held-out draw 2 runs the same simulation as held-out draw 0");
  EXPECT_HAS(m, "not independent");
  t.heldout[2] = draw(-20, 4);
  EXPECT_NO_THROW(benchmark_detail::check_disjoint({t}));
}

TEST_F(Defects, CliRefusesRepeatedDrawsBeforeAnyRun) {
  const std::string suite = (root_ / "suite.json").string(), out = (root_ / "out").string();
  std::ofstream(suite) << tiny_suite(false).dump();
  const auto r = run_cli({"benchmark", suite, "--out", out});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_HAS(r.err, "held-out draws equal training draws");
  EXPECT_FALSE(fs::exists(out));
}

TEST(BenchmarkSuiteKeys, AFixedKeyThatIsAlsoTunedWithAStartIsRefused) {
  json j = tiny_suite();
  j["controllers"][0]["controller"] = {{"lambda1", 5e4}};
  // Without a start of its own the fixed value is where every tuning seed starts.
  EXPECT_EQ(error_of(j), "");
  EXPECT_EQ(start_gains(suite_from_json(j, "", {}), 0).front(), 5e4);
  j["controllers"][0]["parameters"][0]["start"] = 2e4;
  const std::string m = error_of(j);
  EXPECT_HAS(m, "controllers.0.controller.lambda1");
  EXPECT_HAS(m, "also tuned with a start (controllers.0.parameters.0.start)");
  j["controllers"][0]["controller"] = {{"lambda2", 5e4}};  // a fixed key that is not tuned is fine
  EXPECT_EQ(error_of(j), "");
}

TEST(BenchmarkSuiteKeys, ATaskNamedLikeATuningSeedsFileIsRefusedBeforeAnyRun) {
  // seed0 collided with tuned/<controller>/seed0.json: exit 6 after every run.
  json j = tiny_suite();
  j["tasks"][0]["name"] = "seed0";
  EXPECT_HAS(error_of(j), "\"seed0\" is reserved: tuned/<controller>/seed<k>.json");
  j["tasks"][0]["name"] = "seeded";  // only seed<digits> is a seed's file
  EXPECT_EQ(error_of(j), "");
}

TEST(BenchmarkSuiteKeys, NamesThatDifferOnlyInCaseAndOverallInAnyCaseAreRefused) {
  json j = tiny_suite();
  j["controllers"][1]["name"] = "BINN_ntsm";
  EXPECT_HAS(error_of(j), "controllers.1.name");
  EXPECT_HAS(error_of(j), "differ only in case");
  j = tiny_suite();
  j["tasks"].push_back(j["tasks"][0]);
  j["tasks"][1]["name"] = "Straight";
  EXPECT_HAS(error_of(j), "tasks.1.name");
  EXPECT_HAS(error_of(j), "differ only in case");
  j = tiny_suite();
  j["tasks"][0]["name"] = "OverAll";
  EXPECT_HAS(error_of(j), "tasks.0.name: \"OverAll\" is reserved");
}

TEST(BenchmarkSuiteKeys, HorizonBaseAndSeedErrorsNameTheirKey) {
  json j = tiny_suite();
  j["tasks"][0]["horizon"] = 1e-9;  // t_final one step of dt, below the output interval
  EXPECT_EQ(error_of(j).rfind("tasks.0.horizon: ", 0), 0u) << error_of(j);
  j = tiny_suite();
  j["tasks"][0].erase("base");
  EXPECT_EQ(error_of(j).rfind("tasks.0.base: ", 0), 0u) << error_of(j);
  j = tiny_suite();
  j["tasks"][0]["base"] = "/nonexistent/scenario.json";  // a missing file names the key that gives it
  EXPECT_EQ(error_of(j).rfind("tasks.0.base: /nonexistent/scenario.json", 0), 0u) << error_of(j);
  j = tiny_suite();
  j["tasks"][0]["set"]["vessel.m11"] = -1;
  EXPECT_EQ(error_of(j).rfind("tasks.0.base (with tasks.0.set): ", 0), 0u) << error_of(j);
  j = tiny_suite();
  j["seed"] = "7";
  EXPECT_EQ(error_of(j).rfind("seed: must be an integer", 0), 0u) << error_of(j);
}

TEST(BenchmarkSuiteKeys, AbsurdSizesAreRefusedBeforeAnyDraw) {
  SuiteOverrides o;
  o.heldout = 10000000;
  const std::string m = error_of(tiny_suite(), o);
  EXPECT_HAS(m, "profiles.quick.heldout (or --heldout)");
  EXPECT_HAS(m, std::to_string(kMaxSuiteDraws));
}

}  // namespace
}  // namespace usv
