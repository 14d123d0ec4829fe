// Hostile-input hardening: the strict JSON loader (depth, duplicate keys,
// out-of-range numbers, UTF-8, NUL bytes), checked --set paths and seeds,
// checked writes (ENOSPC via /dev/full), stale temporaries, the output-folder
// lock, sweep coherence checks, progress text and the size guard.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <fstream>

#include "core/interrupt.hpp"
#include "core/io.hpp"
#include "core/json_file.hpp"
#include "experiments/output_dir.hpp"
#include "experiments/output_lock.hpp"
#include "experiments/progress.hpp"
#include "experiments/recorder.hpp"
#include "experiments/run.hpp"
#include "experiments/sweep.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

namespace fs = std::filesystem;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("NOT AN InputError: ") + e.what();
  }
  return "NO ERROR";
}

fs::path fresh(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("usvbench_hard_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// --- a) strict JSON ---------------------------------------------------------

TEST(StrictJson, DeepNestingIsRejectedAtOnceWithLineAndColumn) {
  const std::string deep = "{\"description\": " + std::string(100000, '[') + std::string(100000, ']') + "}";
  const std::string e = error_of([&] { parse_json_strict(deep, "sweep.json"); });
  EXPECT_NE(e.find("sweep.json"), std::string::npos) << e;
  EXPECT_NE(e.find("nesting deeper than 64"), std::string::npos) << e;
  EXPECT_NE(e.find("line 1, column 80"), std::string::npos) << e;  // the 65th bracket
  // 64 levels are fine.
  EXPECT_NO_THROW(parse_json_strict(std::string(64, '[') + std::string(64, ']'), "x"));
  EXPECT_NE(error_of([] { parse_json_strict(std::string(65, '[') + std::string(65, ']'), "x"); }).find("deeper"),
            std::string::npos);
  // Brackets inside strings do not count.
  EXPECT_NO_THROW(parse_json_strict("{\"a\": \"" + std::string(1000, '[') + "\\\"\"}", "x"));
}

TEST(StrictJson, DuplicateKeysAreRejectedNamingTheKey) {
  const std::string e = error_of([] { parse_json_strict(R"({"vessel": {"m11": 1, "m22": 2, "m11": 3}})", "s.json"); });
  EXPECT_NE(e.find("s.json"), std::string::npos) << e;
  EXPECT_NE(e.find("vessel.m11"), std::string::npos) << e;
  EXPECT_NE(e.find("duplicate key"), std::string::npos) << e;
  // The same key in two objects is fine; "\u0061" is "a".
  EXPECT_NO_THROW(parse_json_strict(R"({"a": {"k": 1}, "b": {"k": 2}})", "x"));
  EXPECT_NE(error_of([] { parse_json_strict(R"({"a": 1, "\u0061": 2})", "x"); }).find("duplicate key"),
            std::string::npos);
  EXPECT_NE(error_of([] { parse_json_strict(R"([{"x": [1, {"y": 1, "y": 2}]}])", "x"); }).find("0.x.1.y"),
            std::string::npos);
}

TEST(StrictJson, NumberBeyondDoubleRangeIsInputErrorNamingTheKey) {
  const std::string e = error_of([] { parse_json_strict("{\"vessel\": {\"m11\": 1e309}}", "s.json"); });
  EXPECT_NE(e.find("vessel.m11"), std::string::npos) << e;
  EXPECT_NE(e.find("1e309"), std::string::npos) << e;
  EXPECT_NE(e.find("beyond the range of a double"), std::string::npos) << e;
  EXPECT_NE(error_of([] { parse_json_strict("{\"initial\": {\"eta\": [0, -1e400, 0]}}", "s"); }).find("initial.eta.1"),
            std::string::npos);
  // A big integer becomes a double, which is fine.
  EXPECT_NO_THROW(parse_json_strict("{\"a\": 99999999999999999999999}", "x"));
}

TEST(StrictJson, InvalidUtf8IsMalformedAtLoadTime) {
  for (const std::string& bad : {std::string("{\"description\": \"\xff\"}"), std::string("{\"d\": \"\xc0\xaf\"}"),
                                std::string("{\"d\": \"\\ud800\"}")}) {
    const std::string e = error_of([&] { parse_json_strict(bad, "s.json"); });
    EXPECT_NE(e.find("malformed JSON"), std::string::npos) << e;
  }
  EXPECT_TRUE(valid_utf8("caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x9a\xa2"));
  EXPECT_FALSE(valid_utf8("\xed\xa0\x80"));  // a surrogate
  EXPECT_FALSE(valid_utf8("\xe0\x80\xaf"));  // overlong
  EXPECT_FALSE(valid_utf8("\xf4\x90\x80\x80"));  // beyond U+10FFFF
}

TEST(StrictJson, NulByteInAKeyDoesNotCutTheMessage) {
  const json j = parse_json_strict(R"({"vessel": {"m1\u00001": 5}})", "s.json");
  const std::string e = error_of([&] { build_scenario(j); });
  EXPECT_NE(e.find("vessel.m1\\x001: unknown key"), std::string::npos) << e;
  EXPECT_NE(e.find("known keys here"), std::string::npos) << e;  // the rest of the message is there
  EXPECT_EQ(printable(std::string("a\0b\x1b[31m\xff\xc3\xa9", 11)), "a\\x00b\\x1b[31m\\xff\xc3\xa9");
}

TEST(StrictJson, FileReadingIsBoundedAndNamesTheFile) {
  const std::string e = error_of([] { load_json_file("/dev/zero"); });
  EXPECT_NE(e.find("/dev/zero"), std::string::npos) << e;
  EXPECT_NE(e.find("larger than 64 MiB"), std::string::npos) << e;
  EXPECT_NE(error_of([] { load_json_file("/nonexistent/x.json"); }).find("cannot open"), std::string::npos);
}

TEST(StrictJson, TopLevelNullScenarioIsRejectedEvenWithOverrides) {
  json j = nullptr;
  EXPECT_NE(error_of([&] { apply_overrides(j, {"simulation.t_final=2"}); }).find("must be a JSON object"),
            std::string::npos);
  EXPECT_NE(error_of([] { build_scenario(json(nullptr)); }).find("must be a JSON object"), std::string::npos);
}

// --- b) --set paths -----------------------------------------------------------

TEST(SetOverrides, HugeArrayIndexIsInputErrorNamingTheKey) {
  json j = test::paper_scenario("paper_straight");
  const std::string e = error_of([&] { apply_override(j, "initial.eta.99999999999999999999=1"); });
  EXPECT_NE(e.find("initial.eta.99999999999999999999"), std::string::npos) << e;
  EXPECT_NE(e.find("out of range"), std::string::npos) << e;
  EXPECT_EQ(json_at(j, "initial.eta.99999999999999999999"), nullptr);
  EXPECT_EQ(json_at(j, "initial.eta.+1"), nullptr);
  std::size_t k = 0;
  EXPECT_FALSE(parse_index("18446744073709551616", k));
  EXPECT_TRUE(parse_index("2", k));
  EXPECT_EQ(k, 2u);
}

TEST(SetOverrides, ValuesGoThroughTheStrictParser) {
  json j = test::paper_scenario("paper_straight");
  std::string e = error_of([&] { apply_override(j, "vessel.m11=1e309"); });
  EXPECT_NE(e.find("vessel.m11"), std::string::npos) << e;
  EXPECT_NE(e.find("beyond the range"), std::string::npos) << e;
  e = error_of([&] { apply_override(j, "description=" + std::string(100, '[')); });
  EXPECT_NE(e.find("deeper than 64"), std::string::npos) << e;
  e = error_of([&] { apply_override(j, "controller={\"k1\":1,\"k1\":2}"); });
  EXPECT_NE(e.find("duplicate key"), std::string::npos) << e;
  e = error_of([&] { apply_override(j, "description=\xff\xfe"); });
  EXPECT_NE(e.find("not valid UTF-8"), std::string::npos) << e;
  e = error_of([&] { apply_override(j, "descr\xffiption=1"); });
  EXPECT_NE(e.find("not valid UTF-8"), std::string::npos) << e;
  apply_override(j, "observer.type=ideal");  // bare words still work
  EXPECT_EQ(j["observer"]["type"], "ideal");
}

// --- c) seeds -------------------------------------------------------------------

TEST(Seeds, FullUnsignedRangeOneParserForCliAndFiles) {
  EXPECT_EQ(parse_seed("18446744073709551615", "--seed"), 18446744073709551615ULL);
  EXPECT_EQ(parse_seed("0", "--seed"), 0u);
  for (const char* bad : {"18446744073709551616", "-1", "+1", "1e3", " 1", "1 ", "", "0x10", "12abc"})
    EXPECT_NE(error_of([&] { parse_seed(bad, "--seed"); }).find("--seed: must be an integer in [0, "
                                                                 "18446744073709551615]"),
              std::string::npos)
        << bad;
  EXPECT_EQ(seed_from_json(json::parse("18446744073709551615"), "seed"), 18446744073709551615ULL);
  EXPECT_EQ(seed_from_json(json("18446744073709551615"), "seed"), 18446744073709551615ULL);
  EXPECT_NE(error_of([] { seed_from_json(json::parse("18446744073709551616"), "seed"); }).find("seed"),
            std::string::npos);  // parsed as a double: rejected, never rounded
  EXPECT_NE(error_of([] { seed_from_json(json(-1), "seed"); }).find("seed"), std::string::npos);
  const Scenario s = build_scenario(test::with(test::paper_scenario("paper_straight"),
                                               {"simulation.seed=18446744073709551615"}));
  EXPECT_EQ(s.sim.seed, 18446744073709551615ULL);
  EXPECT_NE(error_of([] {
              build_scenario(test::with(test::paper_scenario("paper_straight"), {"simulation.seed=1.5"}));
            }).find("simulation.seed"),
            std::string::npos);
  EXPECT_EQ(parse_long("12", 1, 100, "--runs"), 12);
  EXPECT_NE(error_of([] { parse_long("0", 1, 100, "--runs"); }).find("--runs: must be an integer in [1, 100]"),
            std::string::npos);
  EXPECT_NE(error_of([] { parse_long("2abc", 1, 100, "--runs"); }).find("--runs"), std::string::npos);
}

// --- g) validation of simulation keys -----------------------------------------------

TEST(SimulationKeys, OutputIntervalBeyondTFinalAndHugeTFinalBlameTheRightKey) {
  const json base = test::paper_scenario("paper_straight");
  std::string e = error_of([&] { build_scenario(test::with(base, {"simulation.t_final=2", "simulation.output_interval=5"})); });
  EXPECT_EQ(e.rfind("simulation.output_interval:", 0), 0u) << e;
  e = error_of([&] { build_scenario(test::with(base, {"simulation.t_final=1e9"})); });
  EXPECT_EQ(e.rfind("simulation.t_final:", 0), 0u) << e;
  EXPECT_NE(e.find("1e9 steps"), std::string::npos) << e;
}

TEST(SimulationKeys, OutputSizeGuardRefusesHugeTrajectories) {
  const Scenario big = build_scenario(test::with(test::paper_scenario("paper_straight"), {"simulation.t_final=1e6"}));
  const std::string e = error_of([&] { check_output_size(big, "/tmp"); });
  EXPECT_EQ(e.rfind("simulation.output_interval:", 0), 0u) << e;
  EXPECT_NE(e.find("--force"), std::string::npos) << e;
  EXPECT_NE(e.find("2 GB"), std::string::npos) << e;
  const Scenario ok = build_scenario(test::paper_scenario("paper_circle"));
  EXPECT_NO_THROW(check_output_size(ok, "/tmp"));
  EXPECT_EQ(estimated_trajectory_rows(ok.sim), 20001);
}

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

TEST(SweepChecks, SeedInSweepFileTakesTheFullRange) {
  json s = small_sweep();
  s["seed"] = json::parse("18446744073709551615");
  EXPECT_EQ(sweep_from_json(s, test::source_path("sweeps")).seed, 18446744073709551615ULL);
  s["seed"] = json::parse("18446744073709551616");
  EXPECT_NE(error_of([&] { sweep_from_json(s, test::source_path("sweeps")); }).find("seed"), std::string::npos);
}

// --- i) progress --------------------------------------------------------------------------------

TEST(Progress, EtaIsUnknownBeforeTheFirstUnitAndRightAfterIt) {
  EXPECT_NE(progress_text("simulate", 0, 100, 15, true).find("ETA --"), std::string::npos);
  const std::string t = progress_text("simulate", 1, 100, 15, true);
  EXPECT_NE(t.find("ETA 24m45s"), std::string::npos) << t;  // 15 s per unit, 99 to go
  EXPECT_NE(progress_text("mc", 5, 10, 2, false).find("ETA 2.0s"), std::string::npos);
  EXPECT_EQ(progress_text("mc", 5, 10, 2, false).find('['), std::string::npos);  // no bar in status lines
  EXPECT_NE(progress_text("mc", 10, 10, 2, false).find("done"), std::string::npos);
  EXPECT_EQ(parse_progress_mode("never"), ProgressMode::never);
  EXPECT_NE(error_of([] { parse_progress_mode("sometimes"); }).find("--progress"), std::string::npos);
}

TEST(Progress, StatusLinesWhenStderrIsNotATerminal) {
  ::testing::internal::CaptureStderr();  // stderr becomes a file: not a terminal
  {
    ProgressBar b("montecarlo", true, 0.0);  // a status line at every update (the CLI uses 30 s)
    b.update(1, 4);
    b.update(2, 4);
  }
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(err.find('\r'), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 3) << err;  // two updates and the last line
  EXPECT_NE(err.find("montecarlo  25%  1/4"), std::string::npos) << err;
  ::testing::internal::CaptureStderr();
  {
    ProgressBar quiet("montecarlo", true);  // 30 s: a short run prints nothing
    quiet.update(1, 4);
  }
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

}  // namespace
}  // namespace usv
