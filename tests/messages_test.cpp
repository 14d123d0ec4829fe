// Error messages that name the right key and do not echo megabytes: reproduce
// --t-final that breaks the runs' dt rules names --t-final; choice weights
// whose sum overflows are not "all 0"; optimizer.seed takes 0 .. 2^64 - 1
// like --seed; a tune whose start scores the cap is warned about; a 100 KB
// --set value is echoed as its first 200 bytes (a space-free run of the
// message over 200 bytes is shortened: cli/options.cpp).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "analysis/metric_schema.hpp"
#include "core/json_file.hpp"
#include "core/params.hpp"
#include "experiments/tune/tune.hpp"
#include "temp_dir_test.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

namespace fs = std::filesystem;

class MessagesTest : public test::TempDirTest {};

TEST_F(MessagesTest, ReproduceTFinalThatBreaksTheRunsNamesTFinal) {
  // 1e-9 < dt (0.01) and 0.001 < output_interval: the scenario keys broken are dt and output_interval.
  for (const char* t : {"1e-9", "0.001"}) {
    const auto r = run_cli({"reproduce", "--out", (root_ / "r").string(), "--t-final", t, "--no-figures"});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.err.rfind("usvbench: error: --t-final: ", 0), 0u) << r.err;
    EXPECT_FALSE(fs::exists(root_ / "r"));
  }
}

TEST_F(MessagesTest, ChoiceWeightsThatOverflowAreNotReportedAsZero) {
  json s = load_json_file(test::source_path("sweeps/paper_straight_mc.json"));
  s["base"] = test::source_path("scenarios/paper_straight.json");
  s["variables"][0]["weights"] = {1e308, 1e308, 1.0};
  const fs::path f = root_ / "sweep.json";
  std::ofstream(f) << s.dump();
  const auto r = run_cli({"montecarlo", f.string(), "--out", (root_ / "m").string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("variables.0.weights: must have a finite sum"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("all weights are 0"), std::string::npos) << r.err;
}

TEST_F(MessagesTest, OptimizerSeedTakesTheRangeOfSeed) {
  json j = {{"base", test::source_path("scenarios/paper_straight.json")},
            {"parameters", {{{"key", "controller.lambda1"}, {"low", 1e2}, {"high", 1e8}, {"scale", "log"}}}},
            {"objective", {{"terms", {{{"metric", metric_name(Metric::itae)}, {"weight", 1.0}}}}}},
            {"optimizer", {{"seed", 18446744073709551615ULL}}}};
  EXPECT_EQ(tune_from_json(j, "").optimizer.seed, 18446744073709551615ULL);
  j["optimizer"]["seed"] = "9007199254740993";  // 2^53 + 1: beyond a double
  EXPECT_EQ(tune_from_json(j, "").optimizer.seed, 9007199254740993ULL);
  j["optimizer"]["seed"] = 3.0;
  EXPECT_EQ(tune_from_json(j, "").optimizer.seed, 3u);
  for (const json& bad : {json("18446744073709551616"), json(-1), json(2.5)}) {
    j["optimizer"]["seed"] = bad;
    try {
      tune_from_json(j, "");
      ADD_FAILURE() << bad.dump() << " accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("optimizer.seed: must be an integer in [0, 18446744073709551615]", 0), 0u)
          << e.what();
    }
  }
}

// One draw (the base), one term of weight 2000 normalised at the start: the start scores min(2000, P = 1000) = P.
TEST_F(MessagesTest, ATuneWhoseStartScoresTheCapIsWarnedAbout) {
  json j = {{"base", test::source_path("scenarios/paper_straight.json")},
            {"set", {{"simulation.t_final", 3}}},
            {"parameters", {{{"key", "controller.lambda1"}, {"low", 1e2}, {"high", 1e8}, {"scale", "log"}}}},
            {"objective", {{"terms", {{{"metric", metric_name(Metric::itae)}, {"weight", 2000.0}}}}}},
            {"optimizer", {{"budget", 2}}}};
  const fs::path f = root_ / "tune.json";
  std::ofstream(f) << j.dump();
  const auto r = run_cli({"tune", f.string(), "--out", (root_ / "cap").string(), "--threads", "1", "--no-figures"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("tune: warning: the start scores 1000 >= objective.divergence_penalty 1000 (0 of 1 training"),
            std::string::npos)
      << r.err;
  j["objective"]["terms"][0]["weight"] = 1.0;  // the start scores 1: no warning
  std::ofstream(f, std::ios::trunc) << j.dump();
  const auto ok = run_cli({"tune", f.string(), "--out", (root_ / "ok").string(), "--threads", "1", "--no-figures"});
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_EQ(ok.err.find("warning"), std::string::npos) << ok.err;
}

TEST_F(MessagesTest, HugeSetValuesAreEchoedAsTheirFirst200Bytes) {
  const std::string v(100000, 'x');
  const auto r = run_cli({"simulate", test::source_path("scenarios/paper_straight.json"), "--out",
                          (root_ / "s").string(), "--set", "controller.derivatives=" + v});
  EXPECT_EQ(r.exit_code, 2) << r.err.substr(0, 500);
  EXPECT_LT(r.err.size(), 1000u) << r.err.substr(0, 500);
  EXPECT_NE(r.err.find("controller.derivatives"), std::string::npos) << r.err;
  // The token `"xxx...x")` of 100003 bytes, shortened to 200.
  EXPECT_NE(r.err.find("\"" + std::string(199, 'x') + "...(100003 bytes)"), std::string::npos) << r.err;
  // A value of 200 bytes is shown whole.
  const auto r2 = run_cli({"simulate", test::source_path("scenarios/paper_straight.json"), "--out",
                           (root_ / "s").string(), "--set", "controller.derivatives=" + std::string(197, 'x')});
  EXPECT_NE(r2.err.find("\"" + std::string(197, 'x') + "\")"), std::string::npos) << r2.err;
}

}  // namespace
}  // namespace usv
