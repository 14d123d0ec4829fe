// Hostile runs of `usvbench benchmark` (docs/benchmark.md): SIGINT during the set-up, a run
// that throws, a rebuilt plug-in on --resume, a tuning bar that counts draws, and a garbage
// row of per_draw.csv.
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

namespace fs = std::filesystem;
using test::Defects;
using test::tiny_suite;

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
