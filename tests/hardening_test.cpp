// Hostile-input hardening: the strict JSON loader (depth, duplicate keys,
// out-of-range numbers, UTF-8, NUL bytes), checked --set paths and seeds, and
// the simulation keys with the output size guard. Outputs, lock, interrupts,
// sweeps and progress: hardening_outputs_test.cpp.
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
  // A regular file beyond the bound (sparse: 65 MiB of zeros, no disk used).
  const std::string big = (std::filesystem::temp_directory_path() /
                           ("usvbench_big_" + std::to_string(::getpid()) + ".json")).string();
  std::ofstream(big).close();
  std::filesystem::resize_file(big, std::uintmax_t{65} << 20);
  const std::string e = error_of([&] { load_json_file(big); });
  std::filesystem::remove(big);
  EXPECT_NE(e.find(big), std::string::npos) << e;
  EXPECT_NE(e.find("larger than 64 MiB"), std::string::npos) << e;
  // A device (or FIFO, folder) is not read at all.
  const std::string d = error_of([] { load_json_file("/dev/zero"); });
  EXPECT_NE(d.find("/dev/zero: not a regular file"), std::string::npos) << d;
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

TEST(SimulationKeys, ControlPeriodBeyondTFinalAndDp5MaxStepGivingOver1e9StepsAreRefused) {
  // Found by a hostile tester: control_period = 1e6 allocated 1e9 stored states
  // (std::bad_alloc without a key), max_step = 5e-324 ran for minutes.
  const json base = test::paper_scenario("paper_straight");
  std::string e = error_of([&] {
    build_scenario(test::with(base, {"simulation.t_final=1", "simulation.control_period=1e6"}));
  });
  EXPECT_EQ(e.rfind("simulation.control_period: must not exceed t_final", 0), 0u) << e;
  EXPECT_NO_THROW(build_scenario(test::with(base, {"simulation.t_final=1", "simulation.control_period=1"})));
  // Within t_final, but 1e7 stored states per period (~4 GB): the reviewer's case.
  e = error_of([&] {
    build_scenario(test::with(base, {"simulation.t_final=1e4", "simulation.output_interval=1e4",
                                     "simulation.control_period=1e4"}));
  });
  EXPECT_EQ(e.rfind("simulation.control_period: gives more than 1e5 steps of dt per control period", 0), 0u) << e;
  EXPECT_NO_THROW(build_scenario(test::with(base, {"simulation.control_period=100"})));  // 1e5 steps of 1e-3
  e = error_of([&] {
    build_scenario(test::with(base, {"simulation.integrator=dp5", "simulation.max_step=5e-324"}));
  });
  EXPECT_EQ(e.rfind("simulation.max_step:", 0), 0u) << e;
  EXPECT_NE(e.find("1e9 steps"), std::string::npos) << e;
  // rk4 ignores max_step; 100 s / 1e-7 s is exactly 1e9 steps, still allowed.
  EXPECT_NO_THROW(build_scenario(test::with(base, {"simulation.max_step=5e-324"})));
  EXPECT_NO_THROW(build_scenario(test::with(base, {"simulation.integrator=dp5", "simulation.max_step=1e-7"})));
}

TEST(ControllerKeys, SubnormalBMinIsRefusedNamingTheKeyForEveryController) {
  // tau_r multiplies by 1/b (formed beside the surge law), |b| >= b_min: a
  // subnormal b_min would make 1/b infinite and h = 0 give NaN.
  const json base = test::paper_scenario("paper_straight");
  for (const char* type : {"binn_ntsm", "smc", "nftsm"}) {
    const std::string ty = std::string("controller.type=") + type;
    const std::string e = error_of([&] { build_scenario(test::with(base, {ty, "controller.b_min=4.9e-324"})); });
    EXPECT_EQ(e.rfind("controller.b_min: must be >= 2.2250738585072014e-308", 0), 0u) << type << ": " << e;
    EXPECT_NO_THROW(build_scenario(test::with(base, {ty, "controller.b_min=2.2250738585072014e-308"}))) << type;
  }
}

TEST(IntegerKeys, AWholeFloatUpTo1e9InMagnitudeIsTheSameIntegerAsItsIntegerSpelling) {
  // 1000000000 was accepted and 1e9 refused ("must be an integer, not 1e+09").
  for (const char* v : {"1e9", "1000000000.0", "1000000000"}) {
    json j = test::paper_scenario("paper_straight");
    j["controller"]["p1"] = json::parse(v);
    EXPECT_EQ(error_of([&] { build_scenario(j); }), "controller.p1: must be an odd positive integer (got 1000000000)")
        << v;
  }
  json j = test::paper_scenario("paper_straight");
  j["controller"]["p1"] = 1.0000000001e9;
  EXPECT_NE(error_of([&] { build_scenario(j); }).find("must be an integer"), std::string::npos);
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

}  // namespace
}  // namespace usv
