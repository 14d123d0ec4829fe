// figure8 and waypoints through the binary and the sweep machinery: `list` and
// `defaults` show them, bad waypoint input exits 2 naming the key with nothing
// written, and `--set` and sweep variables address a waypoint coordinate by
// index. Tracking on the shipped scenarios: tests/sea_tasks_test.cpp.
#include <cmath>

#include "cli_fixture.hpp"
#include "experiments/sweep/sweep.hpp"

namespace usv::clitest {
namespace {

TEST_F(CliTest, ListAndDefaultsShowTheNewReferences) {
  const CliResult l = run({"list"});
  ASSERT_EQ(l.exit_code, 0) << l.err;
  for (const char* s : {"figure8", "lemniscate of Gerono", "waypoints", "C3 septic spline"})
    EXPECT_NE(l.out.find(s), std::string::npos) << s << "\n" << l.out;
  const CliResult f = run({"defaults", "--set", "reference.type=figure8"});
  ASSERT_EQ(f.exit_code, 0) << f.err;
  const json jf = json::parse(f.out)["reference"];
  EXPECT_EQ(jf, json::parse(R"({"type":"figure8","cx":0.0,"cy":0.0,"A":300.0,"B":300.0,"period":300.0,"phase":0.0})"));
  const CliResult w = run({"defaults", "--set", "reference.type=waypoints"});
  ASSERT_EQ(w.exit_code, 0) << w.err;
  const json jw = json::parse(w.out)["reference"];
  for (const char* k : {"waypoints", "speed", "leg_speeds", "start", "end"}) EXPECT_TRUE(jw.contains(k)) << k;
  EXPECT_EQ(jw["waypoints"].size(), 6u);
}

TEST_F(CliTest, BadWaypointInputExits2NamingTheKey) {
  const std::string s = paper("paper_straight");
  const std::string t = "reference.type=waypoints";
  expect_bad_input(s, {t, "reference.waypoints=[[0,0]]"}, {"reference.waypoints: needs at least 2 waypoints"});
  expect_bad_input(s, {t, "reference.waypoints=[[0,0],[1,1],[1,1]]"}, {"reference.waypoints.2: equals waypoint 1"});
  expect_bad_input(s, {t, "reference.waypoints=[[0,0],[1,\"x\"]]"}, {"reference.waypoints.1: must be [x, y]"});
  expect_bad_input(s, {t, "reference.waypoints=[[0,0],[1,1e309]]"}, {"reference.waypoints"});
  expect_bad_input(s, {t, "reference.speed=0"}, {"reference.speed: must be > 0"});
  expect_bad_input(s, {t, "reference.leg_speeds=[1,2]"}, {"reference.leg_speeds: must have one entry per leg"});
  expect_bad_input(s, {t, "reference.end=drift"}, {"reference.end"});
  // After a type change the list is the default, not in the file: an index cannot reach it.
  expect_bad_input(s, {t, "reference.waypoints.2.0=15"}, {"reference.waypoints: must be an array of [x, y] pairs"});
  expect_bad_input(s, {"reference.type=figure8", "reference.period=-3"}, {"reference.period: must be > 0"});
}

TEST_F(CliTest, SetAddressesAWaypointCoordinateByIndex) {
  fs::path out;
  const CliResult r = simulate(paper("waypoints"), {kFast, "reference.waypoints.2.0=815.5"}, out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json sc = json::parse(read_text(out / "scenario.json"));
  EXPECT_EQ(sc["reference"]["waypoints"][2][0].get<double>(), 815.5);
  EXPECT_EQ(sc["reference"]["waypoints"][2][1].get<double>(), 300.0);
  expect_bad_input(paper("waypoints"), {"reference.waypoints.9.0=1"}, {"index 9", "out of range"});
}

TEST(ReferenceSweep, AVariableDrawsAWaypointCoordinateByIndex) {
  json sw = {{"base", "../scenarios/waypoints.json"},
             {"runs", 4},
             {"seed", 7},
             {"configurations", {{{"name", "binn_ntsm"}}}},
             {"variables", {{{"key", "reference.waypoints.2.0"}, {"distribution", "uniform"}, {"low", 700}, {"high", 900}},
                            {{"key", "reference.waypoints.3.1"}, {"distribution", "normal"}, {"mean", 0},
                             {"std", 0.05}, {"relative", true}}}}};
  const Sweep s = sweep_from_json(sw, test::source_path("sweeps"));
  std::vector<double> seen;
  for (long i = 0; i < 4; ++i) {
    const RunDraw d = draw_run(s, i);
    const json& w = d.scenario["reference"]["waypoints"];
    const double x = w[2][0].get<double>();
    EXPECT_GE(x, 700);
    EXPECT_LE(x, 900);
    EXPECT_EQ(d.values[0], format_number(x));
    EXPECT_NEAR(w[3][1].get<double>(), 700.0, 700.0 * 0.5);  // 700 (1 + N(0, 0.05))
    EXPECT_NE(w[3][1].get<double>(), 700.0);
    EXPECT_EQ(w[2][1].get<double>(), 300.0);  // the other coordinates stay
    EXPECT_EQ(w.size(), 6u);
    const Scenario sc = build_scenario(configured_scenario(s, d, 0));
    EXPECT_EQ(sc.reference->to_json()["waypoints"][2][0].get<double>(), x);
    seen.push_back(x);
  }
  EXPECT_NE(seen[0], seen[1]);
}

}  // namespace
}  // namespace usv::clitest
