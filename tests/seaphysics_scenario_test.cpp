// The scenario sections of the sea physics (current, sensors, the vessel's
// actuator keys): read, checked naming the key, resolved and rebuilt, drawn by
// sweep variables, and shown by `usvbench list` / `usvbench defaults`.
#include <gtest/gtest.h>

#include <string>

#include "cli_fixture.hpp"
#include "experiments/sim/scenario.hpp"
#include "test_util.hpp"
#include "experiments/sweep/sweep.hpp"
#include "test_paths.hpp"

namespace usv {
namespace {

using test::error_building;

TEST(SeaPhysicsScenario, DefaultsAreOffAndResolvedSectionsRebuildTheSameScenario) {
  const Scenario d = build_scenario(json::object());
  EXPECT_FALSE(d.current->on());
  EXPECT_FALSE(d.sensors.on());
  EXPECT_FALSE(d.vessel.actuator_dynamics());
  const json r = d.resolved();
  EXPECT_EQ(r["current"], json({{"type", "none"}}));
  EXPECT_EQ(r["sensors"]["position_std"], 0.0);
  EXPECT_EQ(r["vessel"]["tau_r_rate_max"], 0.0);
  EXPECT_EQ(d.sensor_sample_period(), d.sim.dt);

  json j = paper_scenario_json("paper_straight");
  j["current"] = {{"type", "gauss_markov"}, {"speed", 0.4}, {"direction", 1.2}};
  j["sensors"] = {{"position_std", 1.5}, {"heading_std", 0.0035}};
  j["vessel"]["tau_u_rate_max"] = 1e5;
  j["vessel"]["actuator_time_constant"] = 0.5;
  const Scenario s = build_scenario(j);
  EXPECT_TRUE(s.current->on());
  EXPECT_TRUE(s.sensors.on());
  EXPECT_TRUE(s.vessel.actuator_dynamics());  // the plant keeps the nominal actuator keys
  const json again = build_scenario(s.resolved()).resolved();
  EXPECT_EQ(again, s.resolved());
  EXPECT_EQ(again["current"]["speed_time_constant"], 300.0);
}

TEST(SeaPhysicsScenario, SamplePeriodDefaultsToTheControlPeriod) {
  json j = json::object();
  j["simulation"] = {{"control_period", 0.05}};
  EXPECT_EQ(build_scenario(j).sensor_sample_period(), 0.05);
  j["sensors"] = {{"sample_period", 0.1}};
  EXPECT_EQ(build_scenario(j).sensor_sample_period(), 0.1);
}

TEST(SeaPhysicsScenario, BadInputNamesTheKey) {
  EXPECT_NE(error_building({{"current", {{"type", "tidal"}}}}).find("current.type"), std::string::npos);
  EXPECT_NE(error_building({{"current", {{"speed", 1.0}}}}).find("current.speed: unknown key"), std::string::npos);
  EXPECT_NE(error_building({{"current", 3}}).find("current"), std::string::npos);
  EXPECT_NE(error_building({{"sensors", {{"rate_std", -1.0}}}}).find("sensors.rate_std"), std::string::npos);
  EXPECT_NE(error_building({{"sensors", {{"gnss", 1.0}}}}).find("sensors.gnss: unknown key"), std::string::npos);
  EXPECT_NE(error_building({{"vessel", {{"tau_u_rate_max", -5.0}}}}).find("vessel.tau_u_rate_max"), std::string::npos);
  // A lag shorter than the step RK4 integrates it with.
  EXPECT_NE(error_building({{"vessel", {{"actuator_time_constant", 1e-4}}}}).find("vessel.actuator_time_constant"),
            std::string::npos);
  EXPECT_NE(error_building({{"currents", json::object()}}).find("unknown scenario section"), std::string::npos);
  EXPECT_NE(error_building({{"sensors", {{"position_std", 1.0}}}, {"simulation", {{"integrator", "dp5"}}}})
                .find("simulation.integrator"),
            std::string::npos);
}

TEST(SeaPhysicsScenario, SweepVariablesDrawTheNewKeys) {
  json base = paper_scenario_json("paper_straight");
  base["current"] = {{"type", "constant"}, {"speed", 0.3}, {"direction", 0.0}};
  json s = {{"base", base}, {"runs", 4}, {"seed", 7}, {"configurations", json::array({{{"name", "a"}}})}};
  s["variables"] = json::array(
      {json{{"key", "current.speed"}, {"distribution", "uniform"}, {"low", 0.1}, {"high", 0.8}},
       json{{"key", "current.direction"}, {"distribution", "uniform"}, {"low", -3.0}, {"high", 3.0}},
       json{{"key", "sensors.position_std"}, {"distribution", "uniform"}, {"low", 0.5}, {"high", 2.0}},
       json{{"key", "vessel.tau_u_rate_max"}, {"distribution", "uniform"}, {"low", 5e4}, {"high", 2e5}}});
  const Sweep sw = sweep_from_json(s, test::source_path("sweeps"));
  for (long run = 0; run < 4; ++run) {
    const RunDraw d = draw_run(sw, run);
    const Scenario sc = build_scenario(configured_scenario(sw, d, 0));
    EXPECT_EQ(format_number(sc.current->params().speed), d.values[0]);
    EXPECT_EQ(format_number(sc.current->params().direction), d.values[1]);
    EXPECT_EQ(format_number(sc.sensors.position_std), d.values[2]);
    EXPECT_EQ(format_number(sc.vessel.tau_u_rate_max), d.values[3]);
    EXPECT_GE(sc.current->params().speed, 0.1);
    EXPECT_LT(sc.current->params().speed, 0.8);
  }
}

using clitest::CliTest;

TEST_F(CliTest, ListAndDefaultsShowTheSeaPhysics) {
  const test::CliResult l = run({"list"});
  ASSERT_EQ(l.exit_code, 0) << l.err;
  for (const char* name : {"currents", "constant", "gauss_markov", "sensors", "actuators", "tau_u_rate_max"})
    EXPECT_NE(l.out.find(name), std::string::npos) << name << "\n" << l.out;
  const test::CliResult d = run({"defaults"});
  ASSERT_EQ(d.exit_code, 0) << d.err;
  for (const char* key : {"\"current\"", "\"sensors\"", "\"position_std\"", "\"sample_period\"", "\"tau_u_rate_max\"",
                          "\"tau_r_rate_max\"", "\"actuator_time_constant\""})
    EXPECT_NE(d.out.find(key), std::string::npos) << key;
  const test::CliResult g = run({"defaults", "--set", "current.type=gauss_markov"});
  ASSERT_EQ(g.exit_code, 0) << g.err;
  EXPECT_NE(g.out.find("\"direction_time_constant\""), std::string::npos) << g.out;
}

}  // namespace
}  // namespace usv
