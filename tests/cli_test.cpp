// The command line (cli/), end to end: runs the real usvbench binary. Every bad input gets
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

#include "cli_fixture.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

namespace fs = std::filesystem;
using namespace clitest;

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

}  // namespace
}  // namespace usv
