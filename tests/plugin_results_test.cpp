// Results that depend on a plug-in. --resume of montecarlo and tune with a plug-in
// rebuilt since the run started: the plug-in files' digests are part of what the
// resume must find unchanged, as for benchmark (benchmark_defects_test.cpp); before,
// both resumed with exit 0 and mixed the old file's rows with the new file's. And a
// benchmark objective on a metric a plug-in controller does not have.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/json_file.hpp"
#include "temp_dir_test.hpp"
#include "test_paths.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

namespace fs = std::filesystem;

json los_scenario() {
  json s = load_json_file(test::source_path("scenarios/paper_straight.json"));
  s["simulation"]["t_final"] = 2;
  s["controller"] = {{"type", "los_pid"}};
  return s;
}

class PluginResults : public test::TempDirTest {
 protected:
  // Runs args, then args + --resume (same file: resumes), then, after one byte is appended
  // to the plug-in, args + --resume again: refused, naming the plug-ins.
  void expect_rebuilt_plugin_refused(const fs::path& so, std::vector<std::string> args, const char* first_note) {
    const auto first = run_cli(args);
    ASSERT_TRUE(first.exit_code == 0 || first.exit_code == 4) << first_note << ": " << first.err;
    args.push_back("--resume");
    const auto same = run_cli(args);  // tune's --stop-after counts all evaluations: it may stop again
    EXPECT_TRUE(same.exit_code == 0 || same.exit_code == 4) << same.err;
    std::ofstream(so, std::ios::app) << 'x';
    const auto r = run_cli(args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("plug-in"), std::string::npos) << r.err;
  }
};

TEST_F(PluginResults, MontecarloRefusesAPluginRebuiltSinceTheRunStarted) {
  const fs::path so = root_ / "p.so", sweep = root_ / "sweep.json", out = root_ / "mc";
  fs::copy_file(std::string(test::plugin_dir()) + "/liblos_pid_plugin.so", so);
  const json sw = {{"base", los_scenario()}, {"runs", 4}, {"seed", 1},
                   {"configurations", json::array({json{{"name", "los"}}})},
                   {"variables", json::array({json{{"key", "initial.eta.0"}, {"distribution", "uniform"},
                                                   {"low", -70}, {"high", -30}}})}};
  std::ofstream(sweep) << sw.dump();
  expect_rebuilt_plugin_refused(so,
                                {"--plugin", so.string(), "montecarlo", sweep.string(), "--out", out.string(),
                                 "--no-figures", "--threads", "1", "--stop-after", "2"},
                                "stopped after 2 runs");
  EXPECT_EQ(load_json_file((out / "plugins.json").string()).size(), 1u);
}

TEST_F(PluginResults, TuneRefusesAPluginRebuiltSinceTheRunStarted) {
  const fs::path so = root_ / "p.so", tune = root_ / "tune.json", out = root_ / "tune";
  fs::copy_file(std::string(test::plugin_dir()) + "/liblos_pid_plugin.so", so);
  const json t = {{"base", los_scenario()},
                  {"parameters", {{{"key", "controller.kp_u"}, {"low", 0.1}, {"high", 2}}}},
                  {"objective", {{"terms", {{{"metric", "itae"}, {"weight", 1.0}}}}}},
                  {"train", {{"scenarios", {{{"label", "a"}, {"set", {{"initial.eta.0", -40}}}}}}}},
                  {"test", {{"scenarios", {{{"label", "b"}, {"set", {{"initial.eta.0", -45}}}}}}}},
                  {"optimizer", {{"budget", 4}, {"seed", 1}}}};
  std::ofstream(tune) << t.dump();
  expect_rebuilt_plugin_refused(so,
                                {"--plugin", so.string(), "tune", tune.string(), "--out", out.string(),
                                 "--no-figures", "--threads", "1", "--stop-after", "2"},
                                "stopped after 2 evaluations");
}

}  // namespace
}  // namespace usv

namespace usv {
namespace {

// An objective on a velocity error, with a controller that declares no ue/ve channels
// (los_pid): refused before any run, naming the metric and the controller. Before, its
// every draw scored as censored (w x 10) and the verdict came from a metric it lacks.
TEST_F(PluginResults, ABenchmarkObjectiveOnAMetricAControllerLacksIsRefused) {
  const fs::path suite = root_ / "suite.json", out = root_ / "bench";
  json j = load_json_file(test::source_path("suites/straight.json"));
  j["tasks"][0]["base"] = test::source_path("scenarios/paper_straight.json");
  j["controllers"] = {j["controllers"][0], {{"name", "pid"}, {"type", "los_pid"},
                                            {"parameters", {{{"key", "controller.kp_u"}, {"low", 0.1}, {"high", 2}}}}}};
  j["objective"]["terms"].push_back({{"metric", "iae_ue"}, {"weight", 1.0}});
  std::ofstream(suite) << j.dump();
  const auto r = run_cli({"--plugin", std::string(test::plugin_dir()) + "/liblos_pid_plugin.so", "benchmark",
                          suite.string(), "--out", out.string(), "--no-figures"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("error: objective: the term on iae_ue is undefined for controller pid"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace usv
