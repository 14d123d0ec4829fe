// cli/main.cpp, end to end: runs the real usvbench binary. Every bad input gets
// a message naming the problem, exit code 2, and leaves the output folder
// without a single file; a diverging run exits 3 with its results; a good run
// exits 0 and its scenario.json reproduces trajectory.csv byte for byte.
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

#include "test_util.hpp"

namespace usv {
namespace {

namespace fs = std::filesystem;

struct CliResult {
  int exit_code = -1;
  std::string out, err;
};

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_text(const fs::path& p, const std::string& s) {
  std::ofstream out(p, std::ios::binary);
  out << s;
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// A fresh folder per test, removed afterwards.
class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    static std::atomic<int> counter{0};
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    root_ = fs::temp_directory_path() /
            ("usvbench_cli_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + "_" + info->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }

  CliResult run(const std::vector<std::string>& args, const std::string& env = "") {
    const fs::path o = root_ / "stdout.txt", e = root_ / "stderr.txt";
    std::string cmd = "CI=1 " + env + " " + quote(USVBENCH_BINARY);
    for (const auto& a : args) cmd += " " + quote(a);
    cmd += " >" + quote(o.string()) + " 2>" + quote(e.string()) + " </dev/null";
    const int rc = std::system(cmd.c_str());
    CliResult r;
    r.exit_code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
    r.out = read_text(o);
    r.err = read_text(e);
    return r;
  }

  // simulate <scenario> --out <fresh dir> --set ... ; the folder is returned in out_dir.
  CliResult simulate(const std::string& scenario, const std::vector<std::string>& sets, fs::path& out_dir) {
    out_dir = root_ / ("out" + std::to_string(runs_++));
    std::vector<std::string> args = {"simulate", scenario, "--out", out_dir.string()};
    for (const auto& s : sets) {
      args.push_back("--set");
      args.push_back(s);
    }
    return run(args);
  }

  static std::string paper(const char* name) { return test::source_path(std::string("scenarios/") + name + ".json"); }

  // A scenario file in the test folder.
  std::string scenario_file(const std::string& text) {
    const fs::path p = root_ / ("scenario" + std::to_string(files_++) + ".json");
    write_text(p, text);
    return p.string();
  }

  // Files (hidden ones included) directly in dir; empty if dir does not exist.
  static std::vector<std::string> files_in(const fs::path& dir) {
    std::vector<std::string> names;
    if (!fs::exists(dir)) return names;
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

  // Bad input: exit 2, every needle in stderr, no file in the output folder.
  void expect_bad_input(const std::string& scenario, const std::vector<std::string>& sets,
                        const std::vector<std::string>& needles) {
    fs::path out;
    const CliResult r = simulate(scenario, sets, out);
    std::string what = scenario;
    for (const auto& s : sets) what += " --set " + s;
    EXPECT_EQ(r.exit_code, 2) << what << "\nstderr: " << r.err;
    for (const auto& n : needles) EXPECT_NE(r.err.find(n), std::string::npos) << what << "\nstderr: " << r.err;
    EXPECT_EQ(r.err.rfind("usvbench: error: ", 0), 0u) << what << "\nstderr: " << r.err;
    EXPECT_TRUE(files_in(out).empty()) << what << ": output folder has files";
  }

  fs::path root_;
  int runs_ = 0, files_ = 0;
};

const char* kFast = "simulation.t_final=2";

TEST_F(CliTest, MalformedJsonExits2WithMalformedJsonMessageAndWritesNothing) {
  const std::string f = scenario_file("{\"vessel\": {\"m11\": 1.2e5,}}\n");
  expect_bad_input(f, {}, {"malformed JSON", f});
  expect_bad_input(scenario_file("{\"vessel\": "), {}, {"malformed JSON"});
  expect_bad_input(scenario_file(""), {}, {"malformed JSON"});
}

TEST_F(CliTest, MissingScenarioFileExits2NamingTheFile) {
  const std::string missing = (root_ / "nope.json").string();
  expect_bad_input(missing, {}, {missing, "cannot open"});
}

TEST_F(CliTest, UnknownKeyInFileOrSetExits2NamingTheKey) {
  json j = test::paper_scenario("paper_straight");
  j["controller"]["lambda3"] = 1.0;
  expect_bad_input(scenario_file(j.dump()), {kFast}, {"controller.lambda3", "unknown key"});
  expect_bad_input(paper("paper_straight"), {kFast, "controller.lambda3=1"}, {"controller.lambda3", "unknown key"});
  expect_bad_input(paper("paper_straight"), {kFast, "simulatoin.dt=1"}, {"simulatoin", "unknown scenario section"});
  expect_bad_input(paper("paper_straight"), {kFast, "initial.eta.7=1"}, {"initial.eta.7"});
}

TEST_F(CliTest, WrongTypeExits2NamingTheKey) {
  json j = test::paper_scenario("paper_straight");
  j["controller"]["k1"] = "fast";
  expect_bad_input(scenario_file(j.dump()), {kFast}, {"controller.k1", "must be a number"});
  expect_bad_input(paper("paper_straight"), {kFast, "controller.k1=fast"}, {"controller.k1", "must be a number"});
  expect_bad_input(paper("paper_straight"), {kFast, "controller.p1=5.5"}, {"controller.p1", "integer"});
  expect_bad_input(paper("paper_straight"), {kFast, "observer.gamma2=[1,2]"}, {"observer.gamma2"});
  expect_bad_input(paper("paper_straight"), {kFast, "controller=3"}, {"controller"});
}

TEST_F(CliTest, NonPhysicalValuesExit2NamingTheKey) {
  const std::string f = paper("paper_straight");
  expect_bad_input(f, {kFast, "vessel.m11=0"}, {"vessel.m11", "> 0"});
  expect_bad_input(f, {kFast, "vessel.m11=-1.2e5"}, {"vessel.m11", "> 0"});
  expect_bad_input(f, {kFast, "vessel.d22=0"}, {"vessel.d22", "> 0"});
  expect_bad_input(f, {kFast, "vessel.d22=-3"}, {"vessel.d22", "> 0"});
  expect_bad_input(f, {kFast, "simulation.dt=0"}, {"simulation.dt", "> 0"});
  expect_bad_input(f, {kFast, "simulation.dt=-0.001"}, {"simulation.dt", "> 0"});
  expect_bad_input(f, {"simulation.t_final=0"}, {"simulation.t_final", "> 0"});
  expect_bad_input(f, {"simulation.t_final=-5"}, {"simulation.t_final", "> 0"});
}

TEST_F(CliTest, SlidingExponentsNotOddOrPNotAboveQExit2NamingTheKey) {
  const std::string f = paper("paper_straight");
  expect_bad_input(f, {kFast, "controller.p1=4"}, {"controller.p1", "odd"});
  expect_bad_input(f, {kFast, "controller.q2=2"}, {"controller.q2", "odd"});
  expect_bad_input(f, {kFast, "controller.p1=3", "controller.q1=5"}, {"controller.p1", "greater than q1"});
  expect_bad_input(f, {kFast, "controller.p2=3", "controller.q2=3"}, {"controller.p2", "greater than q2"});
}

TEST_F(CliTest, UnknownPluginNamesExit2ListingTheValidNames) {
  const std::string f = paper("paper_straight");
  expect_bad_input(f, {kFast, "controller.type=pid"}, {"controller.type", "\"pid\"", "binn_ntsm"});
  expect_bad_input(f, {kFast, "observer.type=kalman"}, {"observer.type", "\"kalman\"", "ideal", "neso", "none"});
  expect_bad_input(f, {kFast, "reference.type=spiral"}, {"reference.type", "\"spiral\"", "circle", "straight"});
  expect_bad_input(f, {kFast, "disturbance.type=waves"}, {"disturbance.type", "\"waves\"", "none", "sinusoids"});
  expect_bad_input(f, {kFast, "simulation.integrator=euler"}, {"simulation.integrator", "rk4", "dp5"});
}

TEST_F(CliTest, UsageErrorsExit2) {
  EXPECT_EQ(run({}).exit_code, 2);
  EXPECT_EQ(run({"simulate", paper("paper_straight")}).exit_code, 2);  // --out missing
  EXPECT_EQ(run({"frobnicate"}).exit_code, 2);
  fs::path out;
  const CliResult r = simulate(paper("paper_straight"), {"novalue"}, out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("key=value"), std::string::npos) << r.err;
  EXPECT_TRUE(files_in(out).empty());
}

TEST_F(CliTest, DivergingRunExits3AndWritesDivergedMetricsAndTrajectory) {
  // lambda1 = 1e30 gives tau_u = 1e30 N: x leaves divergence_bound (1e8) in the first step.
  fs::path out;
  const CliResult r = simulate(paper("paper_straight"), {kFast, "controller.lambda1=1e30"}, out);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("diverged"), std::string::npos) << r.err;
  EXPECT_EQ(files_in(out), (std::vector<std::string>{"metrics.json", "scenario.json", "trajectory.csv"}));
  const json m = json::parse(read_text(out / "metrics.json"));
  EXPECT_TRUE(m["diverged"].get<bool>());
  ASSERT_TRUE(m["diverged_time"].is_number());
  EXPECT_NEAR(m["diverged_time"].get<double>(), 1e-3, 1e-12);
  EXPECT_TRUE(m.contains("diverged_reason"));
  const std::string csv = read_text(out / "trajectory.csv");
  EXPECT_EQ(csv.rfind("t,x,y,psi,", 0), 0u);
  EXPECT_GE(std::count(csv.begin(), csv.end(), '\n'), 2);  // header + the t = 0 row
}

TEST_F(CliTest, TinyDivergenceBoundExits3) {
  // |x0| = 50 > 1: the first step is already beyond the bound.
  fs::path out;
  const CliResult r = simulate(paper("paper_straight"), {kFast, "simulation.divergence_bound=1"}, out);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  const json m = json::parse(read_text(out / "metrics.json"));
  EXPECT_TRUE(m["diverged"].get<bool>());
  EXPECT_TRUE(m["diverged_time"].is_number());
  EXPECT_TRUE(fs::exists(out / "trajectory.csv"));
}

TEST_F(CliTest, SuccessWritesTheThreeFilesAndScenarioJsonReproducesTrajectoryByteForByte) {
  fs::path out;
  const CliResult r = simulate(paper("paper_straight"), {kFast}, out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("ok:"), std::string::npos) << r.out;
  EXPECT_EQ(files_in(out), (std::vector<std::string>{"metrics.json", "scenario.json", "trajectory.csv"}));
  const std::string csv = read_text(out / "trajectory.csv");
  const std::string header = "t,x,y,psi,u,v,r,x_d,y_d,tau_u,tau_r,tau_du,tau_dv,tau_dr,tau_du_hat,tau_dv_hat,"
                             "tau_dr_hat,s1,s2";
  EXPECT_EQ(csv.rfind(header, 0), 0u) << csv.substr(0, 200);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 201);  // header + t = 0, 0.01, ..., 2
  const json m = json::parse(read_text(out / "metrics.json"));
  EXPECT_FALSE(m["diverged"].get<bool>());
  EXPECT_TRUE(m["diverged_time"].is_null());
  EXPECT_EQ(m["t_end"].get<double>(), 2.0);
  EXPECT_EQ(m["samples"].get<long>(), 201);
  const json sj = json::parse(read_text(out / "scenario.json"));
  EXPECT_EQ(sj["simulation"]["t_final"].get<double>(), 2.0);  // the override is in the resolved scenario

  fs::path out2;
  const CliResult r2 = simulate((out / "scenario.json").string(), {}, out2);
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  EXPECT_TRUE(read_text(out2 / "trajectory.csv") == csv) << "trajectory.csv differs on the rerun";
  EXPECT_EQ(read_text(out2 / "scenario.json"), read_text(out / "scenario.json"));
}

TEST_F(CliTest, RerunIntoTheSameFolderReplacesTheFilesAndLeavesNoTemporaries) {
  fs::path out;
  ASSERT_EQ(simulate(paper("paper_straight"), {kFast}, out).exit_code, 0);
  const std::string csv = read_text(out / "trajectory.csv");
  const CliResult r = run({"simulate", paper("paper_straight"), "--out", out.string(), "--set", kFast});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(files_in(out), (std::vector<std::string>{"metrics.json", "scenario.json", "trajectory.csv"}));
  EXPECT_TRUE(read_text(out / "trajectory.csv") == csv);
}

TEST_F(CliTest, ListShowsEveryRegisteredName) {
  const CliResult r = run({"list"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  for (const char* name : {"references:", "straight", "circle", "disturbances:", "sinusoids", "controllers:",
                           "binn_ntsm", "observers:", "neso", "ideal", "none", "integrators:", "rk4", "dp5"})
    EXPECT_NE(r.out.find(name), std::string::npos) << name << "\n" << r.out;
}

TEST_F(CliTest, SimulateHelpExits0AndListsSetAndOut) {
  const CliResult r = run({"simulate", "--help"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("--set"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--out"), std::string::npos) << r.out;
  const CliResult v = run({"--version"});
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_NE(v.out.find("usvbench"), std::string::npos) << v.out;
}

// --- hardening: hostile inputs, concurrent writers, signals, disk full ----------

extern "C" char** environ;

// Starts usvbench in the background (stdout/stderr to files); returns its PID.
pid_t spawn_usvbench(const std::vector<std::string>& args, const fs::path& out, const fs::path& err) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> all = {USVBENCH_BINARY};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_s = {"CI=1"};
  for (char** e = environ; *e; ++e) env_s.push_back(*e);
  std::vector<char*> envp;
  for (auto& e : env_s) envp.push_back(e.data());
  envp.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, USVBENCH_BINARY, &fa, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  return rc == 0 ? pid : -1;
}

// Exit code, -signal if killed by a signal, -1000 on timeout (the process is killed).
int wait_for(pid_t pid, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    int st = 0;
    const pid_t r = ::waitpid(pid, &st, WNOHANG);
    if (r == pid) return WIFEXITED(st) ? WEXITSTATUS(st) : -WTERMSIG(st);
    if (std::chrono::steady_clock::now() > end) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &st, 0);
      return -1000;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

bool wait_until(const std::function<bool()>& cond, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    if (cond()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return cond();
}

bool has_temporary(const fs::path& dir) {
  if (!fs::exists(dir)) return false;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp") != std::string::npos) return true;
  return false;
}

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

// A sweep of 2 configurations, 1 s runs.
std::string tiny_sweep(const fs::path& dir, long runs, double t_final) {
  json s = test::paper_scenario("paper_straight");
  s["simulation"]["t_final"] = t_final;
  json sw = {{"base", s},
             {"runs", runs},
             {"seed", 1},
             {"configurations", json::array({json{{"name", "binn"}}, json{{"name", "smc"}, {"controller", {{"type", "smc"}}}}})},
             {"variables", json::array({json{{"key", "initial.eta.0"}, {"distribution", "uniform"}, {"low", -70}, {"high", -30}}})}};
  const fs::path p = dir / ("sweep_" + std::to_string(runs) + ".json");
  write_text(p, sw.dump(2));
  return p.string();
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
