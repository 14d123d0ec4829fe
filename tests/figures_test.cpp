// Figures are an extra on top of complete results (experiments/io/figures.hpp):
// `usvbench figures DIR` draws them again, a drawing that fails or is stopped
// by Ctrl-C keeps the results and names the redraw command, and no temporary
// or drawing process outlives usvbench. Also the one message form of numeric
// options, the size check of --keep and the final line's invalid-draw count.
#include <gtest/gtest.h>

#include <dirent.h>

#include <fstream>

#include "cli_fixture.hpp"
#include "cli_process.hpp"
#include "experiments/io/figures.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

namespace fs = std::filesystem;
using namespace clitest;

// PIDs of live processes whose command line mentions `needle` (e.g. a result folder).
std::vector<long> processes_mentioning(const std::string& needle) {
  std::vector<long> pids;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmd = read_text(e.path() / "cmdline");
    std::replace(cmd.begin(), cmd.end(), '\0', ' ');
    if (cmd.find(needle) != std::string::npos && std::stol(name) != ::getpid()) pids.push_back(std::stol(name));
  }
  return pids;
}

std::vector<std::string> pngs(const fs::path& dir) {
  std::vector<std::string> names;
  if (!fs::is_directory(dir)) return names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST_F(CliTest, FiguresCommandDrawsTheFiguresOfASweepRunWithoutThem) {
  const std::string sw = tiny_sweep(root_, 3, 1);
  const fs::path mc = root_ / "mc";
  ASSERT_EQ(run({"montecarlo", sw, "--out", mc.string(), "--no-figures"}).exit_code, 0);
  EXPECT_TRUE(pngs(mc / "figures").empty());
  const std::string stale = ".ecdf.png.tmp" + std::to_string(999999);  // a PID that is not alive
  fs::create_directories(mc / "figures");
  write_text(mc / "figures" / stale, "half a png");
  const CliResult r = run({"figures", mc.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(pngs(mc / "figures"), (std::vector<std::string>{"boxplots.png", "ecdf.png"}));
  EXPECT_NE(r.out.find("2 figure(s) of montecarlo"), std::string::npos) << r.out;
  // The files are PNGs.
  EXPECT_EQ(read_text(mc / "figures" / "ecdf.png").substr(1, 3), "PNG");
}

TEST_F(CliTest, FiguresThatCannotBeDrawnKeepTheResultsAndNameTheRedrawCommand) {
  const std::string sw = tiny_sweep(root_, 3, 1);
  const fs::path mc = root_ / "mc";
  ASSERT_EQ(run({"montecarlo", sw, "--out", mc.string(), "--no-figures"}).exit_code, 0);
  const std::string runs = read_text(mc / "runs.csv");
  // figures/ is a file: nothing can be drawn. A resume of the finished sweep
  // finalises again, and the drawing fails.
  fs::remove_all(mc / "figures");
  write_text(mc / "figures", "not a folder");
  const CliResult r = run({"montecarlo", sw, "--out", mc.string(), "--resume"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("figures not drawn"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("usvbench figures " + mc.string()), std::string::npos) << r.err;
  EXPECT_EQ(read_text(mc / "runs.csv"), runs);
  const std::string report = read_text(mc / "report.md");
  EXPECT_NE(report.find("The figures were not drawn"), std::string::npos);
  EXPECT_NE(report.find("usvbench figures " + mc.string()), std::string::npos);
  // The figures command fails the same way (exit 1), then draws them once the folder is back.
  const CliResult f = run({"figures", mc.string()});
  EXPECT_EQ(f.exit_code, 1) << f.err;
  EXPECT_NE(f.err.find("figures not drawn"), std::string::npos) << f.err;
  // A symbolic link in its place is not followed (figures would land outside the folder).
  fs::remove(mc / "figures");
  fs::create_directories(root_ / "outside");
  fs::create_directory_symlink(root_ / "outside", mc / "figures");
  const CliResult l = run({"figures", mc.string()});
  EXPECT_EQ(l.exit_code, 1) << l.err;
  EXPECT_NE(l.err.find("is a symbolic link"), std::string::npos) << l.err;
  EXPECT_TRUE(fs::is_empty(root_ / "outside"));
  fs::remove(mc / "figures");
  EXPECT_EQ(run({"figures", mc.string()}).exit_code, 0);
  EXPECT_EQ(pngs(mc / "figures"), (std::vector<std::string>{"boxplots.png", "ecdf.png"}));
  // The report no longer says they were not drawn: it shows them.
  for (const char* name : {"report.md", "report.html"}) {
    const std::string doc = read_text(mc / name);
    EXPECT_EQ(doc.find("The figures were not drawn"), std::string::npos) << name;
    EXPECT_NE(doc.find("figures/ecdf.png"), std::string::npos) << name;
    EXPECT_NE(doc.find("figures/boxplots.png"), std::string::npos) << name;
  }
}

TEST_F(CliTest, AScriptThatFailsNamesItsReasonNotAGuess) {
  // A matplotlib that cannot be imported (first on PYTHONPATH), then results the script cannot read.
  const fs::path fake = root_ / "fakempl" / "matplotlib";
  fs::create_directories(fake);
  write_text(fake / "__init__.py", "raise ImportError('no matplotlib in this test')\n");
  const std::string sw = tiny_sweep(root_, 2, 1);
  const fs::path mc = root_ / "mc";
  const CliResult r = run({"montecarlo", sw, "--out", mc.string()}, "PYTHONPATH=" + quote((root_ / "fakempl").string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("exit status 3: plot_montecarlo.py: cannot import matplotlib/numpy (no matplotlib in this test)"),
            std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("Traceback"), std::string::npos) << r.err;
  write_text(mc / "runs.csv", "run,config\n0,binn\n");  // no status column
  const CliResult f = run({"figures", mc.string()});
  EXPECT_EQ(f.exit_code, 1) << f.err;
  EXPECT_NE(f.err.find("exit status 5: plot_montecarlo.py: the results cannot be drawn: ValueError"), std::string::npos)
      << f.err;
  EXPECT_EQ(f.err.find("matplotlib"), std::string::npos) << "no matplotlib guess for bad data: " << f.err;
  EXPECT_EQ(f.err.find("draw the figures with"), std::string::npos) << "no advice to run itself again: " << f.err;
}

TEST_F(CliTest, ACommandRefusesAFolderHoldingAnotherCommandsResults) {
  const std::string sw = tiny_sweep(root_, 2, 1);
  const fs::path mc = root_ / "mc";
  ASSERT_EQ(run({"montecarlo", sw, "--out", mc.string(), "--no-figures"}).exit_code, 0);
  const std::string runs = read_text(mc / "runs.csv");
  const CliResult s = run({"simulate", paper("paper_straight"), "--out", mc.string(), "--set", kFast});
  EXPECT_EQ(s.exit_code, 2) << s.err;
  EXPECT_NE(s.err.find("holds the results of `usvbench montecarlo`"), std::string::npos) << s.err;
  EXPECT_FALSE(fs::exists(mc / "trajectory.csv"));
  fs::path one;
  ASSERT_EQ(simulate(paper("paper_straight"), {kFast}, one).exit_code, 0);
  const CliResult m = run({"montecarlo", sw, "--out", one.string(), "--no-figures"});
  EXPECT_EQ(m.exit_code, 2) << m.err;
  EXPECT_NE(m.err.find("holds the results of `usvbench simulate`"), std::string::npos) << m.err;
  const CliResult rep = run({"reproduce", "--out", mc.string(), "--t-final", "1"});
  EXPECT_EQ(rep.exit_code, 2) << rep.err;
  EXPECT_EQ(read_text(mc / "runs.csv"), runs);
  EXPECT_FALSE(fs::exists(mc / "claims.json"));
}

TEST_F(CliTest, SigintWhileDrawingExits130KeepsResultsAndLeavesNoDrawingProcess) {
  // The runs take a moment; the figure script starts once the results are written.
  const std::string sw = tiny_sweep(root_, 4, 1);
  const fs::path mc = root_ / "mc";
  const pid_t p = spawn_usvbench({"montecarlo", sw, "--out", mc.string(), "--threads", "2"}, root_ / "mc.out",
                                 root_ / "mc.err");
  ASSERT_GT(p, 0);
  // draw_figures creates figures/ just before it starts python; matplotlib's import takes longer than 50 ms.
  ASSERT_TRUE(wait_until([&] { return fs::exists(mc / "figures"); }, 60));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ::kill(p, SIGINT);
  const int rc = wait_for(p, 30);
  const std::string err = read_text(root_ / "mc.err");
  EXPECT_EQ(rc, 130) << err;
  EXPECT_EQ(err.find("Traceback"), std::string::npos) << err;
  EXPECT_NE(err.find("usvbench figures " + mc.string()), std::string::npos) << err;
  for (const char* f : {"runs.csv", "summary.json", "paired.json", "report.md"})
    EXPECT_TRUE(fs::exists(mc / f)) << f;
  EXPECT_NE(read_text(mc / "report.md").find("The figures were not drawn"), std::string::npos);
  EXPECT_FALSE(has_temporary(mc));
  EXPECT_TRUE(processes_mentioning(mc.string()).empty()) << "a plotting process outlived usvbench";
  EXPECT_FALSE(fs::exists(mc / ".usvbench.lock"));
}

TEST_F(CliTest, AKilledUsvbenchLeavesNoPlottingScriptBehind) {
  const std::string sw = tiny_sweep(root_, 2, 1);
  const fs::path mc = root_ / "mc";
  ASSERT_EQ(run({"montecarlo", sw, "--out", mc.string(), "--no-figures"}).exit_code, 0);
  // A matplotlib whose import takes 20 s: the script is still starting when usvbench is killed.
  const fs::path fake = root_ / "slowmpl" / "matplotlib";
  fs::create_directories(fake);
  write_text(fake / "__init__.py", "import time\ntime.sleep(20)\nraise ImportError('slow')\n");
  ::setenv("PYTHONPATH", (root_ / "slowmpl").c_str(), 1);
  const pid_t p = spawn_usvbench({"figures", mc.string()}, root_ / "f.out", root_ / "f.err");
  ::unsetenv("PYTHONPATH");
  ASSERT_GT(p, 0);
  ASSERT_TRUE(wait_until([&] { return !processes_mentioning("plot_montecarlo.py").empty(); }, 20))
      << "the figure script never started";
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ::kill(p, SIGKILL);  // usvbench can neither clean up nor stop its child
  EXPECT_EQ(wait_for(p, 30), -SIGKILL);
  // The script checks its parent every 0.5 s; without that it would sleep on for 20 s.
  EXPECT_TRUE(wait_until([&] { return processes_mentioning(mc.string()).empty(); }, 5))
      << "the plotting script outlived its killed parent by more than 5 s";
}

TEST_F(CliTest, NumericOptionsGiveOneMessageFormNamingTheOption) {
  const std::string sw = tiny_sweep(root_, 1, 1);
  const std::string tune = test::source_path("tuning/paper_straight_binn_ntsm.json");
  auto bad = [&](const std::vector<std::string>& args, const std::string& needle) {
    const CliResult r = run(args);
    EXPECT_EQ(r.exit_code, 2) << needle << ": " << r.err;
    EXPECT_EQ(r.err.rfind("usvbench: error: " + needle, 0), 0u) << r.err;
    EXPECT_LT(r.err.size(), 200u) << "no 300-digit range: " << r.err;
  };
  const std::string mc = (root_ / "mc").string();
  bad({"montecarlo", sw, "--out", mc, "--keep", "-1"}, "--keep: must be an integer in [0, 1000000000] (got \"-1\")");
  bad({"montecarlo", sw, "--out", mc, "--stop-after", "x"}, "--stop-after: must be an integer in [0, ");
  bad({"tune", tune, "--out", mc, "--budget", "abc"}, "--budget: must be an integer in [1, 1000000000] (got \"abc\")");
  bad({"tune", tune, "--out", mc, "--threads", "5000"}, "--threads: must be an integer in [0, 1024]");
  bad({"tune", tune, "--out", mc, "--seed", "18446744073709551616"},
      "--seed: must be an integer in [0, 18446744073709551615]");
  bad({"benchmark", test::source_path("suites/straight.json"), "--out", mc, "--budget", "0"},
      "--budget: must be an integer in [1, ");
  bad({"reproduce", "--out", mc, "--t-final", "-2"}, "--t-final: must be a finite number > 0 (got \"-2\")");
  bad({"reproduce", "--out", mc, "--t-final", "inf"}, "--t-final: must be a finite number > 0");
  // An empty value is a bad value, not an absent option.
  bad({"montecarlo", sw, "--out", mc, "--runs", ""}, "--runs: must be an integer in [1, ");
  bad({"montecarlo", sw, "--out", mc, "--seed", ""}, "--seed: must be an integer in [0, ");
  bad({"montecarlo", sw, "--out", mc, "--threads", ""}, "--threads: must be an integer in [0, 1024]");
  bad({"montecarlo", sw, "--out", mc, "--shard", ""}, "--shard: expected k/n");
  bad({"reproduce", "--out", mc, "--threads", ""}, "--threads: must be an integer in [0, 1024]");
  EXPECT_TRUE(files_in(mc).empty());
}

TEST_F(CliTest, KeptTrajectoriesAreSizedBeforeTheSweepStarts) {
  // 2 configurations x 1e6 runs x (100 s / 0.01 s + 1) rows x ~600 B: far beyond 2 GB.
  const std::string sw = tiny_sweep(root_, 1000000, 100);
  const fs::path mc = root_ / "mc";
  const CliResult r = run({"montecarlo", sw, "--out", mc.string(), "--keep", "1000000", "--no-figures"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--keep: would write 1000000 runs x 2 configurations"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
  EXPECT_TRUE(files_in(mc).empty());
  // A modest --keep passes the check and keeps every trajectory it promised.
  const std::string small = tiny_sweep(root_, 2, 1);
  const CliResult ok = run({"montecarlo", small, "--out", (root_ / "ok").string(), "--keep", "2", "--no-figures"});
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  for (const char* run_dir : {"run_0/binn", "run_0/smc", "run_1/binn", "run_1/smc"})
    EXPECT_TRUE(fs::exists(root_ / "ok" / "trajectories" / run_dir / "trajectory.csv")) << run_dir;
}

TEST_F(CliTest, FinalLineCountsTheInvalidDrawsOfRunsCsv) {
  // m11 drawn in [-2e5, 2e5] (the base value lies inside, so run 0 is valid for this
  // seed): a negative mass is a non-physical scenario, recorded as an invalid row.
  json s = test::paper_scenario("paper_straight");
  s["simulation"]["t_final"] = 0.2;
  json sweep = {{"base", s},
                {"runs", 40},
                {"seed", 7},
                {"configurations", json::array({json{{"name", "binn"}}})},
                {"variables", json::array({json{{"key", "vessel.m11"}, {"distribution", "uniform"},
                                                {"low", -2e5}, {"high", 2e5}}})}};
  const fs::path f = root_ / "invalid.json";
  const fs::path mc = root_ / "mc";
  for (long seed = 7; seed < 60; ++seed) {  // a seed whose run 0 draws a positive mass
    sweep["seed"] = seed;
    write_text(f, sweep.dump());
    fs::remove_all(mc);
    const CliResult r = run({"montecarlo", f.string(), "--out", mc.string(), "--no-figures"});
    if (r.exit_code == 2) continue;  // run 0 invalid: refused at load time
    ASSERT_EQ(r.exit_code, 0) << r.err;
    long invalid = 0, rows = 0;
    const auto ls = test::lines(read_text(mc / "runs.csv"));
    const auto head = test::fields(ls.at(0));
    const auto col = std::find(head.begin(), head.end(), "status") - head.begin();
    for (std::size_t i = 1; i < ls.size(); ++i, ++rows) invalid += test::fields(ls[i]).at(col) == "invalid";
    EXPECT_EQ(rows, 40);
    EXPECT_GT(invalid, 5);  // about half of 40 draws
    EXPECT_LT(invalid, 35);
    EXPECT_NE(r.out.find(", " + std::to_string(invalid) + " invalid draws"), std::string::npos) << r.out;
    return;
  }
  FAIL() << "no seed in [7, 60) gave a valid run 0";
}

}  // namespace
}  // namespace usv
