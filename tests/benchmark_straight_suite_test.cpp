// The one-task suite suites/straight.json (the fair comparison on the paper's
// straight path) and the retired `usvbench compare`:
//  * the suite's task is paper_straight (100 s) under the limits 3e5 N /
//    2e6 N m with the variables of sweeps/paper_straight_mc.json, and its four
//    controllers tune four gains each (ground: the scenario and sweep files);
//  * its primary family is 3 baselines x (1 task + overall) = 6, and the quick
//    profile's held-out size passes the design check by the formula
//    6 x 2/2^n < alpha, while the smallest n that fails it is refused naming
//    the key (ground: the formula in the test);
//  * a controller's section on a task keeps the scenario's printed gains for
//    binn_ntsm and ntsm and only the shared virtual law for the others (ground:
//    the scenario file);
//  * `usvbench compare ANYTHING` exits 2 with one message that names `usvbench
//    benchmark` and suites/straight.json, and writes nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "core/json_file.hpp"
#include "experiments/benchmark/benchmark.hpp"
#include "temp_dir_test.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

namespace fs = std::filesystem;

const std::string kSuite = test::source_path("suites/straight.json");

TEST(StraightSuite, OneTaskOnThePaperStraightPathWithTheDrawsOfItsSweep) {
  const Suite s = load_suite(kSuite);
  ASSERT_EQ(s.tasks.size(), 1u);
  const SuiteTask& t = s.tasks[0];
  EXPECT_EQ(t.name, "straight");
  EXPECT_EQ(json_at(t.scenario, "simulation.t_final")->get<double>(), 100.0);
  EXPECT_EQ(json_at(t.scenario, "vessel.tau_u_max")->get<double>(), 3e5);
  EXPECT_EQ(json_at(t.scenario, "vessel.tau_r_max")->get<double>(), 2e6);
  EXPECT_EQ(json_at(t.scenario, "reference.type")->get<std::string>(),
            json_at(test::paper_scenario("paper_straight"), "reference.type")->get<std::string>());
  const json sweep = load_json_file(test::source_path("sweeps/paper_straight_mc.json"));
  EXPECT_EQ(t.sweep.source["variables"], sweep["variables"]);
  EXPECT_EQ(s.profile_name, "quick");
  EXPECT_EQ(static_cast<long>(t.train.size()), s.profile.train_draws);
  EXPECT_EQ(static_cast<long>(t.heldout.size()), s.profile.heldout);
  ASSERT_EQ(s.controllers.size(), 4u);
  const char* names[] = {"binn_ntsm", "ntsm", "smc", "nftsm"};
  for (std::size_t c = 0; c < 4; ++c) {
    EXPECT_EQ(s.controllers[c].name, names[c]);
    EXPECT_EQ(s.controllers[c].type, names[c]);
    EXPECT_EQ(tuned_keys(s.controllers[c].tune[0]).size(), 4u) << names[c];
  }
  EXPECT_EQ(s.proposed, "binn_ntsm");
}

TEST(StraightSuite, QuickProfilePassesTheDesignCheckAndOneDrawFewerThanNeededIsRefused) {
  const Suite quick = load_suite(kSuite);
  ASSERT_EQ(family_size(quick), 3 * (1 + 1));
  const auto formula = [](long n) { return std::min(1.0, 6.0 * std::ldexp(2.0, -static_cast<int>(n))); };
  EXPECT_DOUBLE_EQ(check_design(quick, false), formula(quick.profile.heldout));
  EXPECT_LT(formula(quick.profile.heldout), quick.alpha);
  // The sizes docs/benchmark.md ("One-task suites") states.
  EXPECT_EQ(quick.profile.budget, 60);
  EXPECT_EQ(quick.profile.tuning_seeds, 1);
  EXPECT_EQ(quick.profile.train_draws, 4);
  EXPECT_EQ(quick.profile.heldout, 10);
  EXPECT_NEAR(formula(10), 0.0117, 5e-5);
  SuiteOverrides full;
  full.profile = "full";
  const Suite f = load_suite(kSuite, full);
  EXPECT_EQ(f.profile.tuning_seeds, 3);
  EXPECT_EQ(f.profile.heldout, 128);
  EXPECT_LT(check_design(f, false), 1e-20);  // n = 128: the normal approximation
  // n = 8 is the least that can conclude (6 x 2/256 = 0.047), n = 7 cannot (0.094).
  EXPECT_LT(formula(8), 0.05);
  EXPECT_GE(formula(7), 0.05);
  SuiteOverrides seven;
  seven.heldout = 7;
  const Suite small = load_suite(kSuite, seven);
  std::string err;
  try {
    check_design(small, false);
  } catch (const InputError& e) {
    err = e.what();
  }
  EXPECT_EQ(err.rfind("profiles.quick.heldout (or --heldout): 7 held-out draws", 0), 0u) << err;
  EXPECT_NE(err.find("raise heldout to at least 8"), std::string::npos) << err;
  EXPECT_DOUBLE_EQ(check_design(small, true), formula(7));  // --force runs anyway
}

TEST(StraightSuite, ControllerSectionKeepsThePrintedGainsOfTheNtsmFamilyOnly) {
  const json sc = test::paper_scenario("paper_straight");
  const json& printed = sc["controller"];
  ASSERT_EQ(printed["type"], "binn_ntsm");
  const json b = task_controller_section("binn_ntsm", json::object(), sc);
  EXPECT_EQ(b, printed);
  const json n = task_controller_section("ntsm", json::object(), sc);
  EXPECT_EQ(n["type"], "ntsm");
  EXPECT_EQ(n["derivatives"], "exact");
  EXPECT_EQ(n["lambda1"], printed["lambda1"]);
  const json m = task_controller_section("smc", {{"k1s", 7e4}}, sc);
  EXPECT_EQ(m["type"], "smc");
  EXPECT_EQ(m["k1s"], 7e4);
  EXPECT_FALSE(m.contains("lambda1"));
  // A scenario whose controller section carries the virtual law passes it to every controller.
  const json law = {{"controller", {{"type", "binn_ntsm"}, {"k1", 1.6}, {"k2", 2}, {"D", 10}, {"lambda1", 3e4}}}};
  const json n2 = task_controller_section("nftsm", json::object(), law);
  EXPECT_EQ(n2, json({{"type", "nftsm"}, {"k1", 1.6}, {"k2", 2}, {"D", 10}}));
}

class RetiredCompareTest : public test::TempDirTest {};

TEST_F(RetiredCompareTest, CompareExits2PointingToBenchmarkAndTheConvertedSuiteAndWritesNothing) {
  const fs::path out = root_ / "out";
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"compare", test::source_path("suites/straight.json"), "--out", out.string()},
        std::vector<std::string>{"compare", "missing.json", "--out", out.string(), "--budget", "0", "--resume"},
        std::vector<std::string>{"compare"}}) {
    const auto r = run_cli(args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.err.rfind("usvbench: error: compare: retired in favour of `usvbench benchmark`", 0), 0u) << r.err;
    EXPECT_NE(r.err.find("usvbench benchmark suites/straight.json --out DIR"), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_FALSE(fs::exists(out));
  }
  EXPECT_TRUE(fs::is_regular_file(kSuite));
}

}  // namespace
}  // namespace usv
