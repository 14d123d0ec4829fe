// The command line (cli/) hardening, end to end on the real usvbench binary: hostile inputs,
// concurrent writers on one folder, signals, disk full, stale temporaries and the
// progress bar. Bad inputs and good runs: cli_test.cpp.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_fixture.hpp"
#include "cli_process.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

namespace fs = std::filesystem;
using namespace clitest;

// --- hardening: hostile inputs, concurrent writers, signals, disk full ----------

TEST_F(CliTest, StrictJsonProblemsExit2NamingTheKeyAndWriteNothing) {
  const std::string dup = scenario_file("{\"vessel\": {\"m11\": 1.2e5, \"m11\": 2e5}}");
  expect_bad_input(dup, {kFast}, {dup, "vessel.m11", "duplicate key"});
  expect_bad_input(scenario_file("{\"vessel\": {\"m11\": 1e309}}"), {kFast}, {"vessel.m11", "1e309", "range"});
  expect_bad_input(scenario_file("{\"description\": \"caf\xe9\"}"), {kFast}, {"malformed JSON", "UTF-8"});
  expect_bad_input(paper("paper_straight"), {kFast, "description=caf\xe9"}, {"description", "UTF-8"});
  expect_bad_input(paper("paper_straight"), {kFast, "vessel.m11=1e309"}, {"vessel.m11", "range"});
  expect_bad_input(scenario_file("{\"vessel\": {\"m1\\u00001\": 5}}"), {kFast},
                   {"vessel.m1\\x001: unknown key", "known keys here"});
  expect_bad_input(scenario_file("null"), {kFast}, {"must be a JSON object"});
  expect_bad_input(scenario_file("[1, 2]"), {kFast}, {"must be a JSON object"});
  expect_bad_input(scenario_file(std::string(200, '[') + std::string(200, ']')), {}, {"deeper than 64", "line 1"});
}

TEST_F(CliTest, DeeplyNestedSweepDescriptionIsRefusedAtOnce) {
  const std::string f = scenario_file("{\"description\": " + std::string(100000, '[') + std::string(100000, ']') +
                                      ", \"base\": {}, \"configurations\": [{\"name\": \"a\"}]}");
  const auto t0 = std::chrono::steady_clock::now();
  const CliResult r = run({"montecarlo", f, "--out", (root_ / "mc").string(), "--no-figures"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("nesting deeper than 64"), std::string::npos) << r.err;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0);
  EXPECT_TRUE(files_in(root_ / "mc").empty());
}

TEST_F(CliTest, ImplausibleVesselCoefficientsAreBadInputNotADivergence) {
  expect_bad_input(paper("paper_straight"), {kFast, "vessel.m11=1e308"}, {"vessel.m11", "must be <= 1e15"});
  expect_bad_input(paper("paper_straight"), {kFast, "vessel.d33=2e15"}, {"vessel.d33", "must be <= 1e15"});
  // And tiny ones: 1/m22 = inf would make the plant's and the observers' 0 * (1/m) NaN.
  expect_bad_input(paper("paper_straight"), {kFast, "vessel.m22=5e-324"}, {"vessel.m22", "must be >= 1e-6"});
  expect_bad_input(paper("paper_straight"), {kFast, "vessel.d11=1e-9"}, {"vessel.d11", "must be >= 1e-6"});
  // The perturbed plant too: 1.2e5 * (1 + 1e12) > 1e15.
  expect_bad_input(paper("paper_straight"), {kFast, "model_error.m11=1e12"}, {"model_error", "vessel.m11"});
  fs::path out;  // a very large but possible vessel still runs
  EXPECT_NE(simulate(paper("paper_straight"), {kFast, "vessel.m33=1e14"}, out).exit_code, 2);
}

TEST_F(CliTest, HugeSetIndexExits2NamingTheKey) {
  expect_bad_input(paper("paper_straight"), {kFast, "initial.eta.99999999999999999999=1"},
                   {"initial.eta.99999999999999999999", "out of range"});
}

TEST_F(CliTest, SimulationKeysBlameTheRightKey) {
  expect_bad_input(paper("paper_straight"), {"simulation.t_final=2", "simulation.output_interval=5"},
                   {"simulation.output_interval", "t_final"});
  expect_bad_input(paper("paper_straight"), {"simulation.t_final=1e9"}, {"simulation.t_final", "1e9 steps"});
}

TEST_F(CliTest, OutputSizeGuardRefusesHugeTrajectoriesUnlessForced) {
  fs::path out;
  const CliResult r = simulate(paper("paper_straight"), {"simulation.t_final=1e6"}, out);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("simulation.output_interval"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
  EXPECT_TRUE(files_in(out).empty());
  const CliResult f = run({"simulate", paper("paper_straight"), "--out", (root_ / "forced").string(), "--force",
                           "--set", kFast});
  EXPECT_EQ(f.exit_code, 0) << f.err;
}

TEST_F(CliTest, SeedsShardsRunsAndThreadsAreCheckedParses) {
  const std::string sw = tiny_sweep(root_, 1, 1);
  const std::string mc = (root_ / "mc").string();
  auto bad = [&](const std::vector<std::string>& extra, const std::string& needle) {
    std::vector<std::string> args = {"montecarlo", sw, "--out", mc, "--no-figures"};
    args.insert(args.end(), extra.begin(), extra.end());
    const CliResult r = run(args);
    EXPECT_EQ(r.exit_code, 2) << needle << ": " << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
    EXPECT_TRUE(files_in(mc).empty()) << needle;
  };
  bad({"--seed", "18446744073709551616"}, "--seed: must be an integer in [0, 18446744073709551615]");
  bad({"--seed", "-1"}, "--seed");
  bad({"--shard", "1/2abc"}, "--shard: expected k/n");
  bad({"--shard", "3/2"}, "--shard");
  bad({"--runs", "0"}, "--runs: must be an integer in [1, ");
  bad({"--threads", "100000"}, "--threads: must be an integer in [0, 1024]");
  bad({"--progress", "sometimes"}, "--progress");
  const CliResult rep = run({"reproduce", "--out", (root_ / "rep").string(), "--threads", "100000"});
  EXPECT_EQ(rep.exit_code, 2) << rep.err;
  EXPECT_NE(rep.err.find("--threads"), std::string::npos) << rep.err;
  const CliResult ok = run({"montecarlo", sw, "--out", mc, "--no-figures", "--seed", "18446744073709551615"});
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  const json stored = json::parse(read_text(fs::path(mc) / "sweep.json"));
  EXPECT_EQ(stored["seed"].get<std::uint64_t>(), 18446744073709551615ULL);
  // --replay takes the sweep from the folder: a sweep file or --seed beside it is refused.
  const CliResult rp = run({"montecarlo", sw, "--replay", mc, "--run", "0", "--seed", "3"});
  EXPECT_EQ(rp.exit_code, 2) << rp.err;
  EXPECT_NE(rp.err.find("--replay: the sweep"), std::string::npos) << rp.err;
}

TEST_F(CliTest, SecondWriterOnTheSameFolderExits5AndTheFirstFinishesIntact) {
  const fs::path out = root_ / "shared";
  const pid_t a = spawn_usvbench({"simulate", paper("paper_straight"), "--out", out.string(), "--set",
                                  "simulation.t_final=1000", "--set", "simulation.output_interval=0.1"},
                                 root_ / "a.out", root_ / "a.err");
  ASSERT_GT(a, 0);
  ASSERT_TRUE(wait_until([&] { return read_text(out / ".usvbench.lock") == std::to_string(a) + "\n"; }, 20))
      << "the first writer never took the lock";
  const CliResult b = run({"simulate", paper("paper_straight"), "--out", out.string(), "--set", kFast});
  const bool a_still_running = ::kill(a, 0) == 0;
  EXPECT_EQ(b.exit_code, 5) << b.err;
  EXPECT_NE(b.err.find(out.string()), std::string::npos) << b.err;
  EXPECT_NE(b.err.find("PID " + std::to_string(a)), std::string::npos) << b.err;
  EXPECT_TRUE(a_still_running);
  ASSERT_EQ(wait_for(a, 300), 0) << read_text(root_ / "a.err");
  EXPECT_EQ(files_in(out), (std::vector<std::string>{"metrics.json", "scenario.json", "trajectory.csv"}));
  const std::string csv = read_text(out / "trajectory.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 10001);
  EXPECT_EQ(json::parse(read_text(out / "scenario.json"))["simulation"]["t_final"].get<double>(), 1000.0);
}

void expect_signal_stops_simulate(CliTest* t, const fs::path& out, int sig, int code, const std::string& name,
                                  const fs::path& root) {
  const pid_t p = spawn_usvbench({"simulate", test::source_path("scenarios/paper_straight.json"), "--out",
                                  out.string(), "--set", "simulation.t_final=1e5", "--set",
                                  "simulation.output_interval=1"},
                                 root / (name + ".out"), root / (name + ".err"));
  ASSERT_GT(p, 0);
  const fs::path tmp = out / (".trajectory.csv.tmp" + std::to_string(p));
  ASSERT_TRUE(wait_until([&] { return fs::exists(tmp); }, 20)) << "the run never started writing";
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ::kill(p, sig);
  EXPECT_EQ(wait_for(p, 30), code) << read_text(root / (name + ".err"));
  EXPECT_FALSE(has_temporary(out)) << name;
  EXPECT_FALSE(fs::exists(out / "trajectory.csv")) << name;
  EXPECT_FALSE(fs::exists(out / ".usvbench.lock")) << name;
  (void)t;
}

TEST_F(CliTest, SigintAndSigtermDuringSimulateExit130And143LeavingNoTemporary) {
  expect_signal_stops_simulate(this, root_ / "int", SIGINT, 130, "int", root_);
  expect_signal_stops_simulate(this, root_ / "term", SIGTERM, 143, "term", root_);
}

TEST_F(CliTest, OneSigtermDeliveredTwiceIsOneRequestAndLongInMemoryRunsStopOnTheFirst) {
  // GNU timeout signals its child and then the child's process group: the same
  // SIGTERM twice within microseconds. That once took the "second signal"
  // path: exit without a word, the new output folder left behind.
  const fs::path out = root_ / "twice";
  const pid_t p = spawn_usvbench({"simulate", paper("paper_straight"), "--out", out.string(), "--set",
                                  "simulation.t_final=1e5", "--set", "simulation.output_interval=1"},
                                 root_ / "twice.out", root_ / "twice.err");
  ASSERT_GT(p, 0);
  const fs::path tmp = out / (".trajectory.csv.tmp" + std::to_string(p));
  ASSERT_TRUE(wait_until([&] { return fs::exists(tmp); }, 20)) << "the run never started writing";
  ::kill(p, SIGTERM);
  std::this_thread::sleep_for(std::chrono::microseconds(200));
  ::kill(p, SIGTERM);  // the run is still stopping: it looks at the flag every 256 steps
  EXPECT_EQ(wait_for(p, 30), 143) << read_text(root_ / "twice.err");
  EXPECT_NE(read_text(root_ / "twice.err").find("interrupted by SIGTERM"), std::string::npos)
      << read_text(root_ / "twice.err");
  EXPECT_FALSE(fs::exists(out)) << files_in(out).size() << " files left";

  // A Monte Carlo of long in-memory runs (1e5 s each) stops on the first request:
  // no task starts after it and the running ones look at the flag, so it is out
  // well inside the 1 s repeat window and a second signal is never needed.
  const std::string sw = tiny_sweep(root_, 4, 1e5);
  const fs::path mc = root_ / "mc2";
  const pid_t q = spawn_usvbench({"montecarlo", sw, "--out", mc.string(), "--no-figures", "--threads", "2"},
                                 root_ / "mc2.out", root_ / "mc2.err");
  ASSERT_GT(q, 0);
  ASSERT_TRUE(wait_until([&] { return fs::exists(mc / "sweep.json"); }, 30));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ::kill(q, SIGINT);
  EXPECT_EQ(wait_for(q, 30), 130) << read_text(root_ / "mc2.err");
  EXPECT_NE(read_text(root_ / "mc2.err").find("interrupted by SIGINT"), std::string::npos)
      << read_text(root_ / "mc2.err");
  EXPECT_FALSE(has_temporary(mc));
  EXPECT_FALSE(fs::exists(mc / ".usvbench.lock"));
}

TEST_F(CliTest, SigintDuringMontecarloStopsWithinTheGraceTime) {
  // In-memory runs never check the flag: the handler's forced exit stops the process.
  const std::string sw = tiny_sweep(root_, 100000, 100);
  const fs::path mc = root_ / "mc";
  const pid_t p = spawn_usvbench({"montecarlo", sw, "--out", mc.string(), "--no-figures", "--threads", "2"},
                                 root_ / "mc.out", root_ / "mc.err");
  ASSERT_GT(p, 0);
  ASSERT_TRUE(wait_until([&] { return fs::exists(mc / "sweep.json"); }, 30));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const auto t0 = std::chrono::steady_clock::now();
  ::kill(p, SIGINT);
  EXPECT_EQ(wait_for(p, 30), 130) << read_text(root_ / "mc.err");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0);
  EXPECT_FALSE(has_temporary(mc));
  EXPECT_FALSE(fs::exists(mc / ".usvbench.lock"));
}

TEST_F(CliTest, DiskFullIsAnIoErrorExit6WithTheReasonAndNothingHalfWritten) {
  const fs::path out = root_ / "full";
  // The 50th checked write (a trajectory row) fails with ENOSPC.
  const CliResult r = run({"simulate", paper("paper_straight"), "--out", out.string(), "--set", kFast},
                          "USVBENCH_FAIL_WRITE=50");
  EXPECT_EQ(r.exit_code, 6) << r.err;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("trajectory.csv"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("stopped early"), std::string::npos) << r.err;
  EXPECT_TRUE(files_in(out).empty()) << "files left: " << files_in(out).size();
  // A failure in metrics.json after the trajectory (header + 201 rows = 202 writes, then metrics.json).
  const CliResult m = run({"simulate", paper("paper_straight"), "--out", out.string(), "--set", kFast},
                          "USVBENCH_FAIL_WRITE=203");
  EXPECT_EQ(m.exit_code, 6) << m.err;
  EXPECT_NE(m.err.find("metrics.json"), std::string::npos) << m.err;
  EXPECT_TRUE(files_in(out).empty());
}

TEST_F(CliTest, DiskFullWhileStreamingRunsCsvLeavesNoHalfFileAndResumeFinishesIt) {
  const std::string sw = tiny_sweep(root_, 3, 0.2);
  const fs::path mc = root_ / "mc";
  ASSERT_EQ(run({"montecarlo", sw, "--out", mc.string(), "--no-figures"}).exit_code, 0);
  const std::string expected = read_text(mc / "runs.csv");
  fs::remove(mc / "runs.csv");
  // Resuming a complete journal writes sweep.json, shard.json, then runs.csv (streamed): its first write fails.
  const CliResult r = run({"montecarlo", sw, "--out", mc.string(), "--no-figures", "--resume"}, "USVBENCH_FAIL_WRITE=3");
  EXPECT_EQ(r.exit_code, 6) << r.err;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("runs.csv"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(mc / "runs.csv"));
  EXPECT_FALSE(has_temporary(mc));
  ASSERT_EQ(run({"montecarlo", sw, "--out", mc.string(), "--no-figures", "--resume"}).exit_code, 0);
  EXPECT_EQ(read_text(mc / "runs.csv"), expected);
}

TEST_F(CliTest, StaleTemporariesOfDeadProcessesAreRemovedByTheNextCommand) {
  const fs::path out = root_ / "stale";
  fs::create_directories(out);
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  write_text(out / (".trajectory.csv.tmp" + std::to_string(child)), "t,x\n1,2\n");
  ASSERT_EQ(run({"simulate", paper("paper_straight"), "--out", out.string(), "--set", kFast}).exit_code, 0);
  EXPECT_EQ(files_in(out), (std::vector<std::string>{"metrics.json", "scenario.json", "trajectory.csv"}));
}

TEST_F(CliTest, ProgressAlwaysShowsABarWithAnEta) {
  const CliResult r = run({"simulate", paper("paper_straight"), "--out", (root_ / "p").string(), "--progress",
                           "always", "--set", kFast});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("simulate ["), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("ETA"), std::string::npos) << r.err;
  const CliResult n = run({"simulate", paper("paper_straight"), "--out", (root_ / "n").string(), "--progress",
                           "never", "--set", kFast});
  EXPECT_EQ(n.exit_code, 0);
  EXPECT_TRUE(n.err.empty()) << n.err;
}

}  // namespace
}  // namespace usv
