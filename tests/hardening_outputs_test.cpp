// Hardening of outputs and long runs: checked writes (ENOSPC via /dev/full),
// stale temporaries, the output-folder lock, interrupts, sweep coherence checks
// and progress text. Hostile inputs: hardening_test.cpp.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <fstream>

#include "core/interrupt.hpp"
#include "core/io.hpp"
#include "core/json_file.hpp"
#include "experiments/io/output_dir.hpp"
#include "experiments/io/output_lock.hpp"
#include "experiments/io/progress.hpp"
#include "experiments/run/recorder.hpp"
#include "experiments/run/run.hpp"
#include "experiments/sweep/sweep.hpp"
#include "hardening_util.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

namespace fs = std::filesystem;
using test::error_of;
using test::fresh;

// --- e) checked writes ----------------------------------------------------------------

TEST(CheckedWrites, DiskFullIsAnIoErrorWithTheSystemReason) {
  // /dev/full accepts fwrite into the buffer and fails the flush with ENOSPC.
  std::FILE* f = open_for_writing("/dev/full");
  write_all(f, std::string(100, 'x'), "/dev/full");
  try {
    close_file(f, "/dev/full");
    ADD_FAILURE() << "no error";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("No space left on device"), std::string::npos) << e.what();
  }
  EXPECT_EQ(f, nullptr);
  // The recorder checks its writes too: a big enough stream hits the device at once.
  CsvRecorder rec("/dev/full");
  Sample smp{};
  EXPECT_THROW(
      {
        for (int i = 0; i < 100000; ++i) rec.on_sample(smp);
        rec.close();
      },
      IoError);
}

TEST(CheckedWrites, UnwritableTargetLeavesNoTemporary) {
  const fs::path d = fresh("unwritable");
  fs::create_directories(d / "metrics.json");  // rename onto a folder fails
  try {
    write_file_atomic((d / "metrics.json").string(), "{}\n");
    ADD_FAILURE() << "no error";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot move"), std::string::npos) << e.what();
  }
  for (const auto& e : fs::directory_iterator(d)) EXPECT_EQ(e.path().filename(), "metrics.json");
  fs::remove_all(d);
}

TEST(CheckedWrites, StaleTemporariesOfDeadProcessesAreRemoved) {
  const fs::path d = fresh("stale");
  // A PID that is surely dead: a child that already exited and was reaped.
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  const std::string dead = std::to_string(child), alive = std::to_string(::getpid());
  fs::create_directories(d / "runs" / "a");
  for (const fs::path& p : {d / (".trajectory.csv.tmp" + dead), d / ("report.md.tmp" + dead),
                           d / "runs" / "a" / (".metrics.json.tmp" + dead), d / (".keep.tmp" + alive),
                           d / "notes.tmp", d / "data.csv"})
    std::ofstream(p) << "x";
  EXPECT_EQ(remove_stale_temporaries(d.string()), 2);
  EXPECT_TRUE(fs::exists(d / ("report.md.tmp" + dead)));  // not our (hidden) naming: left alone
  EXPECT_FALSE(fs::exists(d / (".trajectory.csv.tmp" + dead)));
  EXPECT_FALSE(fs::exists(d / "runs" / "a" / (".metrics.json.tmp" + dead)));
  EXPECT_TRUE(fs::exists(d / (".keep.tmp" + alive)));
  EXPECT_TRUE(fs::exists(d / "notes.tmp"));
  EXPECT_TRUE(fs::exists(d / "data.csv"));
  fs::remove_all(d);
}

// --- d) output lock -----------------------------------------------------------------------

TEST(OutputLockTest, AnEmptyOutputFolderNameIsBadInput) {
  EXPECT_THROW(OutputLock(""), InputError);
}

TEST(OutputLockTest, SecondWriterIsRefusedNamingFolderAndPid) {
  const fs::path d = fresh("lock");
  {
    OutputLock a(d.string());
    EXPECT_TRUE(fs::exists(d / kLockFileName));
    EXPECT_EQ(std::stol(test::slurp((d / kLockFileName).string())), ::getpid());
    try {
      OutputLock b(d.string());  // flock locks are per open file: refused in one process too
      ADD_FAILURE() << "second lock taken";
    } catch (const OutputFolderBusy& e) {
      EXPECT_EQ(e.holder_pid(), ::getpid());
      EXPECT_NE(std::string(e.what()).find(d.string()), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("PID " + std::to_string(::getpid())), std::string::npos) << e.what();
    }
  }
  EXPECT_FALSE(fs::exists(d / kLockFileName));  // released and removed
  { OutputLock again(d.string()); }
  const fs::path created = d / "new";
  { OutputLock c(created.string()); }
  EXPECT_FALSE(fs::exists(created)) << "an empty folder the lock created stays behind";
  fs::remove_all(d);
}

// --- f) interrupts ---------------------------------------------------------------------------

TEST(Interrupts, FlagBecomesInterruptedException) {
  install_interrupt_handlers();
  EXPECT_FALSE(interrupted());
  EXPECT_NO_THROW(throw_if_interrupted());
  ::raise(SIGTERM);
  EXPECT_TRUE(interrupted());
  EXPECT_EQ(interrupt_signal(), SIGTERM);
  try {
    throw_if_interrupted();
    ADD_FAILURE();
  } catch (const Interrupted& e) {
    EXPECT_EQ(e.exit_code(), 143);
  }
  test_hooks::reset_interrupt();  // also cancels the forced-exit alarm
  EXPECT_FALSE(interrupted());
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  ::sigaction(SIGINT, &dfl, nullptr);
  ::sigaction(SIGTERM, &dfl, nullptr);
}

// --- h) sweeps ---------------------------------------------------------------------------------

json small_sweep() {
  json s = load_json_file(test::source_path("sweeps/paper_straight_mc.json"));
  json base = load_json_file(test::source_path("scenarios/paper_straight.json"));
  base["simulation"]["t_final"] = 2;
  s["base"] = base;
  s["runs"] = 3;
  return s;
}

TEST(SweepChecks, ControllerVariableReachesEveryConfiguration) {
  json s = small_sweep();
  // Two configurations of the same controller type that both leave lambda1 to the draw.
  json c0 = s["configurations"][0], c1 = s["configurations"][3];
  c0["controller"].erase("lambda1");
  c1["controller"].erase("lambda1");
  s["configurations"] = json::array({c0, c1});
  s["variables"] = json::array({json{{"key", "controller.lambda1"}, {"distribution", "uniform"}, {"low", 1e4},
                                     {"high", 5e4}}});
  const Sweep sw = sweep_from_json(s, test::source_path("sweeps"));
  const RunDraw d = draw_run(sw, 1);
  ASSERT_EQ(d.values.size(), 1u);
  for (std::size_t c = 0; c < 2; ++c) {
    const json j = configured_scenario(sw, d, c);
    EXPECT_EQ(format_number(j["controller"]["lambda1"].get<double>()), d.values[0]) << c;  // recorded == used
    EXPECT_EQ(build_scenario(j).resolved()["controller"]["lambda1"], j["controller"]["lambda1"]);
  }
}

TEST(SweepChecks, IncoherentVariablesAreRejectedNamingTheVariable) {
  const std::string dir = test::source_path("sweeps");
  auto err = [&](const json& s) { return error_of([&] { sweep_from_json(s, dir); }); };
  json s = small_sweep();
  // The shipped first configuration sets lambda1 itself.
  s["variables"] = json::array({json{{"key", "controller.lambda1"}, {"distribution", "uniform"}, {"low", 1},
                                     {"high", 2}}});
  std::string e = err(s);
  EXPECT_NE(e.find("variables.0.key: controller.lambda1 is also set by configuration \"binn_ntsm\""),
            std::string::npos) << e;
  // A configuration without that key: named, with the variable.
  s = small_sweep();
  json c1 = s["configurations"][1];  // smc
  s["configurations"] = json::array({c1});
  s["variables"] = json::array({json{{"key", "controller.lambda1"}, {"distribution", "uniform"}, {"low", 1},
                                     {"high", 2}}});
  e = err(s);
  EXPECT_NE(e.find("configurations.0 (smc)"), std::string::npos) << e;
  EXPECT_NE(e.find("variables.0"), std::string::npos) << e;
  EXPECT_NE(e.find("this one has no such key"), std::string::npos) << e;
  // A key every configuration has, drawn out of range: the draw is named, not a missing key.
  s = small_sweep();
  s["variables"] = json::array({json{{"key", "simulation.divergence_bound"}, {"distribution", "uniform"},
                                     {"low", -2}, {"high", -1}}});
  e = err(s);
  EXPECT_NE(e.find("simulation.divergence_bound: must be"), std::string::npos) << e;
  EXPECT_NE(e.find("(drawn by variables.0, in run 0)"), std::string::npos) << e;
  EXPECT_EQ(e.find("no such key"), std::string::npos) << e;
  // Two variables on one key.
  s = small_sweep();
  s["variables"].push_back(s["variables"][4]);
  e = err(s);
  EXPECT_NE(e.find("is already drawn by variables.4"), std::string::npos) << e;
  // choice with all weights 0.
  s = small_sweep();
  s["variables"][0]["weights"] = {0, 0, 0};
  e = err(s);
  EXPECT_NE(e.find("variables.0.weights"), std::string::npos) << e;
  // only_if on a key missing from the base.
  s = small_sweep();
  s["variables"][1]["only_if"] = {{"disturbanse.type", "wave_spectrum"}};
  e = err(s);
  EXPECT_NE(e.find("variables.1.only_if: disturbanse.type"), std::string::npos) << e;
  // only_if on a key a configuration sets.
  s = small_sweep();
  s["variables"][1]["only_if"] = {{"controller.type", "smc"}};
  e = err(s);
  EXPECT_NE(e.find("variables.1.only_if: controller.type is set by configuration"), std::string::npos) << e;
}

TEST(SweepChecks, ConfigurationNamesAreSafeFolderNames) {
  for (const char* bad : {"..", ".", "a/b", "x y", "", "a\\b", "k\xc3\xa9", "a:b"}) {
    json s = small_sweep();
    s["configurations"][0]["name"] = bad;
    const std::string e = error_of([&] { sweep_from_json(s, test::source_path("sweeps")); });
    EXPECT_NE(e.find("configurations.0.name"), std::string::npos) << bad << ": " << e;
  }
  json s = small_sweep();
  s["configurations"][0]["name"] = "binn-ntsm_v1.2";
  EXPECT_NO_THROW(sweep_from_json(s, test::source_path("sweeps")));
}

TEST(SweepChecks, RunsBeyondTheIntegerRangeAreRejected) {  // fuzz_sweep: UB in the double -> long cast
  json s = small_sweep();
  s["runs"] = 2.0555555555555556e43;
  EXPECT_NE(error_of([&] { sweep_from_json(s, test::source_path("sweeps")); }).find("runs: must be an integer in [1, "
                                                                                    "1000000000]"),
            std::string::npos);
}

TEST(SweepChecks, RunsTimesConfigurationsBeyond8e9TasksAreRefusedNamingRuns) {
  // One journal bit per task and a counter per 64: 64 configurations x 1e9 runs
  // wanted ~16 GB and ended in std::bad_alloc (hostile tester); 8e9 tasks are ~2 GB.
  json s = small_sweep();
  const std::size_t configs = s["configurations"].size();
  ASSERT_GE(configs, 2u);
  s["runs"] = 1e9;  // 1e9 x configs > 8e9 once there are 9 or more
  while (s["configurations"].size() < 9) {
    json c = s["configurations"][0];
    c["name"] = c["name"].get<std::string>() + "_" + std::to_string(s["configurations"].size());
    s["configurations"].push_back(c);
  }
  const std::string e = error_of([&] { sweep_from_json(s, test::source_path("sweeps")); });
  EXPECT_EQ(e.rfind("runs: (or --runs) times the 9 configurations", 0), 0u) << e;
  EXPECT_NE(e.find("at most 8e9 tasks"), std::string::npos) << e;
  s["runs"] = 8e9 / static_cast<double>(s["configurations"].size());
  s["runs"] = std::floor(s["runs"].get<double>());
  EXPECT_EQ(error_of([&] { sweep_from_json(s, test::source_path("sweeps")); }), "NO ERROR");
}

TEST(SweepChecks, SeedInSweepFileTakesTheFullRange) {
  json s = small_sweep();
  s["seed"] = json::parse("18446744073709551615");
  EXPECT_EQ(sweep_from_json(s, test::source_path("sweeps")).seed, 18446744073709551615ULL);
  s["seed"] = json::parse("18446744073709551616");
  EXPECT_NE(error_of([&] { sweep_from_json(s, test::source_path("sweeps")); }).find("seed"), std::string::npos);
}

// --- i) progress --------------------------------------------------------------------------------

}  // namespace
}  // namespace usv
