// Hostile inputs of `usvbench benchmark` (docs/benchmark.md): held-out draws
// that are the same runs as training draws (or as each other) when nothing
// consumes the seed, a rebuilt plug-in on --resume, a key both fixed and tuned,
// huge sizes and SIGINT during the set-up, names that collide in case, the
// exact key of a bad horizon, a string seed, a run that throws, a garbage row
// of per_draw.csv, and a tuning bar that counts draws.
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <thread>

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

namespace fs = std::filesystem;

// One 2 s task on the straight path (its disturbance is the deterministic eq. 49), two controllers.
json tiny_suite(bool variables = true) {
  json j = {{"seed", 5},
            {"tasks", {{{"name", "straight"}, {"base", test::source_path("scenarios/paper_straight.json")}, {"horizon", 2},
                        {"set", {{"vessel.tau_u_max", 3e5}, {"vessel.tau_r_max", 2e6}}}}}},
            {"controllers",
             {{{"name", "binn_ntsm"}, {"type", "binn_ntsm"},
               {"parameters", {{{"key", "controller.lambda1"}, {"low", 1e3}, {"high", 1e6}, {"scale", "log"}}}}},
              {{"name", "smc"}, {"type", "smc"},
               {"parameters", {{{"key", "controller.k1s"}, {"low", 1e3}, {"high", 1e7}, {"scale", "log"}}}}}}},
            {"objective", {{"terms", {{{"metric", "itae"}, {"weight", 1.0}}}}}},
            {"optimizer", {{"algorithm", "LN_BOBYQA"}}},
            {"profiles", {{"quick", {{"budget", 1}, {"tuning_seeds", 1}, {"train_draws", 3}, {"heldout", 7}}},
                          {"full", {{"budget", 1}, {"tuning_seeds", 1}, {"train_draws", 1}, {"heldout", 7}}}}}};
  if (variables)
    j["variables"] = {{{"key", "model_error.m11"}, {"distribution", "uniform"}, {"low", -0.2}, {"high", 0.2}}};
  return j;
}

std::string error_of(const json& j, const SuiteOverrides& o = {}) {
  try {
    suite_from_json(j, "", o);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_HAS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

using Defects = test::TempDirTest;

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

TEST(BenchmarkSetup, AnInterruptStopsTheSetUp) {
  install_interrupt_handlers();
  std::raise(SIGINT);
  EXPECT_THROW(suite_from_json(tiny_suite(), ""), Interrupted);
  clear_interrupt();
}

TEST_F(Defects, SigintStopsALargeSetUpPromptlyWithNothingWritten) {
  const fs::path suite = root_ / "suite.json", out = root_ / "out";
  std::ofstream(suite) << tiny_suite().dump();
  const pid_t p = clitest::spawn_usvbench({"benchmark", suite.string(), "--out", out.string(), "--heldout", "300000"},
                                 root_ / "o.txt", root_ / "e.txt");
  ASSERT_GT(p, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ::kill(p, SIGINT);
  EXPECT_EQ(clitest::wait_for(p, 30), 130);
  const std::string err = test::slurp((root_ / "e.txt").string());
  EXPECT_HAS(err, "interrupted by SIGINT");  // the set-up saw the flag: not the forced exit
  EXPECT_EQ(err.find("not stopping by itself"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out));
}

// A disturbance that throws once the run is under way (as a plug-in's compute may).
class ThrowingDisturbance final : public Disturbance {
 public:
  Vec3 eval(double t) const override {
    if (t > 0.5) throw std::runtime_error("the test disturbance fails");
    return Vec3::Zero();
  }
  Vec3 rate(double) const override { return Vec3::Zero(); }
  json to_json() const override { return {{"type", "test_throws"}}; }
};

TEST_F(Defects, ARunThatThrowsNamesTheTaskTheDrawAndTheController) {
  register_disturbance("test_throws", "test: throws after 0.5 s",
                       [](const json&, const std::string&, const DisturbanceContext&) {
                         return std::make_unique<ThrowingDisturbance>();
                       });
  json j = tiny_suite();
  j["tasks"][0]["set"]["disturbance"] = {{"type", "test_throws"}};
  BenchmarkOptions o;
  o.out = (root_ / "out").string();
  o.analysis = false;
  std::string m;
  try {
    run_benchmark(suite_from_json(j, ""), o);
  } catch (const std::runtime_error& e) {
    m = e.what();
  }
  EXPECT_HAS(m, "task straight, training draw 0 (seed ");
  EXPECT_HAS(m, "controller binn_ntsm: the test disturbance fails");
}

TEST_F(Defects, ARebuiltPluginRefusesResume) {
  const fs::path so = root_ / "p.so", suite = root_ / "suite.json", out = root_ / "out";
  fs::copy_file(std::string(test::plugin_dir()) + "/liblos_pid_plugin.so", so);
  json j = tiny_suite();
  j["controllers"][1] = {{"name", "pid"}, {"type", "los_pid"},
                         {"parameters", {{{"key", "controller.kp_u"}, {"low", 0.1}, {"high", 2}}}}};
  std::ofstream(suite) << j.dump();
  const std::vector<std::string> args = {"--plugin", so.string(), "benchmark", suite.string(), "--out",
                                         out.string(), "--no-figures"};
  ASSERT_EQ(run_cli(args).exit_code, 0);
  const json d = load_json_file((out / "design.json").string());
  ASSERT_TRUE(d["suite"].contains("plugins"));
  EXPECT_EQ(d["suite"]["plugins"].size(), 1u);
  auto resumed = args;
  resumed.push_back("--resume");
  EXPECT_EQ(run_cli(resumed).exit_code, 0);  // the same bytes: resumes
  std::ofstream(so, std::ios::app) << 'x';   // a rebuilt plug-in (same types, other bytes)
  const auto r = run_cli(resumed);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_HAS(r.err, "plug-in file");
}

TEST_F(Defects, TuningProgressCountsDraws) {
  const std::string suite = (root_ / "suite.json").string(), out = (root_ / "out").string();
  std::ofstream(suite) << tiny_suite().dump();
  const auto r = run_cli({"benchmark", suite, "--out", out, "--no-figures", "--progress", "always", "--threads", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // 2 controllers x 1 tuning seed x (budget 1 + start) x 3 training draws = 12 simulations;
  // counted per evaluation the bar would show 1/4 .. 4/4.
  EXPECT_HAS(r.err, "  1/12  ");
  EXPECT_HAS(r.err, "  12/12  ");
  EXPECT_EQ(r.err.find("/4  "), std::string::npos) << r.err;
}

TEST_F(Defects, FiguresRefuseAGarbageRowOfPerDraw) {
  test::SyntheticBenchmark b;
  b.write(root_);
  const std::string f = (root_ / "per_draw.csv").string();
  auto corrupt = [&](std::size_t line, std::size_t field, const std::string& value) {
    b.write(root_);
    auto rows = test::lines(test::slurp(f));
    auto cells = test::fields(rows[line - 1]);
    cells[field] = value;
    std::string l;
    for (std::size_t i = 0; i < cells.size(); ++i) l += (i ? "," : "") + cells[i];
    rows[line - 1] = l;
    std::ofstream o(f);
    for (const auto& x : rows) o << x << "\n";
  };
  BenchmarkAnalysisOptions ao;
  ao.figures = false;
  corrupt(2, 6, "garbage");  // line 2: a training row's score
  EXPECT_HAS(test::error_of([&] { write_benchmark_analysis(root_.string(), ao); }), "per_draw.csv: line 2: score");
  corrupt(3, 3, "x7");  // a training row's draw seed
  EXPECT_HAS(test::error_of([&] { write_benchmark_analysis(root_.string(), ao); }), "per_draw.csv: line 3: draw_seed");
  const std::size_t status = test::fields(test::lines(test::slurp(f))[0]).size() - 1;
  corrupt(4, status, "fine");  // a held-out row's status
  EXPECT_HAS(test::error_of([&] { write_benchmark_analysis(root_.string(), ao); }), "per_draw.csv: line 4: status");
}

}  // namespace
}  // namespace usv
