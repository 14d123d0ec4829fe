// Cross-key checks of build_scenario that a hostile round found missing: each
// case gave a silently different run (exit 0) or blamed the controller (exit 3).
#include <gtest/gtest.h>

#include <string>

#include "experiments/sim/scenario.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

using test::error_building;

json short_straight() {
  json j = paper_scenario_json("paper_straight");
  j["simulation"]["t_final"] = 2.0;
  j["simulation"]["output_interval"] = 0.1;
  return j;
}

// The sample index is t / T_s: a period below dt is a noise the loop never sees
// change within a step, and at 1e-300 the index overflowed and froze the noise.
TEST(ScenarioCrossChecks, SensorSamplePeriodBelowDtIsRefused) {
  json j = short_straight();
  j["sensors"] = {{"position_std", 1.0}, {"sample_period", 1e-300}};
  const std::string e = error_building(j);
  EXPECT_NE(e.find("sensors.sample_period"), std::string::npos) << e;
  EXPECT_NE(e.find("at least simulation.dt"), std::string::npos) << e;
  j["sensors"]["sample_period"] = 1e-4;
  EXPECT_NE(error_building(j).find("sensors.sample_period"), std::string::npos);
  j["sensors"]["sample_period"] = 1e-3;  // = dt
  EXPECT_EQ(error_building(j), "");
}

// A rate limit without a lag acts through one rk4 step; under dp5 it would be
// a lag of the initial step simulation.dt, so results would depend on dt.
TEST(ScenarioCrossChecks, RateLimitWithoutLagNeedsRk4) {
  json j = short_straight();
  j["vessel"]["tau_u_rate_max"] = 1e5;
  EXPECT_EQ(error_building(j), "");
  j["simulation"]["integrator"] = "dp5";
  const std::string e = error_building(j);
  EXPECT_NE(e.find("vessel.actuator_time_constant"), std::string::npos) << e;
  j["vessel"]["actuator_time_constant"] = 0.5;
  EXPECT_EQ(error_building(j), "");
}

// References that overflow are bad input naming the reference, not a divergence
// of the controller at t = 0.
TEST(ScenarioCrossChecks, AReferenceThatIsNotFiniteIsBadInput) {
  const json waypoints = paper_scenario_json("waypoints");
  const json figure8 = paper_scenario_json("figure8");
  const std::vector<std::pair<json, std::pair<std::string, json>>> cases = {
      {waypoints, {"speed", 1e-308}},
      {waypoints, {"speed", 1e308}},
      {waypoints, {"waypoints", json::array({json::array({0, 0}), json::array({1e-300, 0})})}},
      {waypoints, {"waypoints", json::array({json::array({-1e308, 0}), json::array({1e308, 0})})}},
      {figure8, {"period", 1e-300}},
  };
  for (const auto& [base, kv] : cases) {
    json j = base;
    j["simulation"]["t_final"] = 2.0;
    j["simulation"]["output_interval"] = 0.1;
    j["reference"][kv.first] = kv.second;
    const std::string e = error_building(j);
    EXPECT_EQ(e.rfind("reference", 0), 0u) << kv.first << "=" << kv.second.dump() << ": " << e;
  }
  EXPECT_EQ(error_building(waypoints), "");
  EXPECT_EQ(error_building(figure8), "");
}

}  // namespace
}  // namespace usv
