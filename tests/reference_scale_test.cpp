// A reference whose values, or the squares the guidance forms of them, would
// overflow is bad input naming the key responsible (exit 2), not a divergence
// at t = 0 (exit 3, as figure8.A = 1e308 gave): each reference type checks its
// sizes against kMaxReferenceValue and its derivatives size * rate^k, and the
// scenario checks the position over [0, t_final]. The ground: the bound's
// square (the guidance's speed^2 and distance^2) is finite with a margin, and
// a value that would overflow it (1e155) is refused while 1e6 builds.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include "experiments/sim/scenario.hpp"
#include "references/reference.hpp"
#include "temp_dir_test.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

namespace fs = std::filesystem;
using test::error_building;

json short_scenario(const char* name) {
  json j = paper_scenario_json(name);
  j["simulation"]["t_final"] = 2.0;
  j["simulation"]["output_interval"] = 0.1;
  return j;
}

TEST(ReferenceScale, TheBoundKeepsTheSquaresTheGuidanceFormsFinite) {
  EXPECT_TRUE(std::isfinite(8 * kMaxReferenceValue * kMaxReferenceValue));
  EXPECT_FALSE(std::isfinite(1e155 * 1e155));  // what the bound refuses would overflow
}

TEST(ReferenceScale, SizesSpeedsAndRatesOutOfRangeAreRefusedNamingTheKey) {
  struct Case {
    const char* scenario;
    const char* key;
    json value;
    std::string prefix;
  };
  const std::vector<Case> cases = {
      {"figure8", "A", 1e308, "reference.A: "},
      {"figure8", "A", 1e155, "reference.A: "},
      {"figure8", "B", 1e308, "reference.B: "},
      {"figure8", "period", 1e-60, "reference.period: "},
      {"figure8", "cx", -1e300, "reference.cx: "},
      {"paper_circle", "radius", 1e308, "reference.radius: "},
      {"paper_circle", "omega", 1e60, "reference.omega: "},
      {"paper_circle", "cy", 1e200, "reference.cy: "},
      {"paper_straight", "a", 1e200, "reference.a: "},
      {"paper_straight", "y0", -1e160, "reference.y0: "},
      {"waypoints", "speed", 1e200, "reference.speed: "},
      {"waypoints", "waypoints", json::array({json::array({0, 0}), json::array({1e300, 0})}),
       "reference.waypoints.1.0: "},
      {"waypoints", "leg_speeds", json::array({8, 8, 1e300, 8, 8}), "reference.leg_speeds.2: "},
  };
  for (const auto& c : cases) {
    json j = short_scenario(c.scenario);
    j["reference"][c.key] = c.value;
    const std::string e = error_building(j);
    EXPECT_EQ(e.rfind(c.prefix, 0), 0u) << c.scenario << " " << c.key << "=" << c.value.dump() << ": " << e;
  }
  // Values each in range whose position leaves the range over the horizon: named by the scenario's check.
  json s = short_scenario("paper_straight");
  s["reference"]["a"] = 1e149;
  s["simulation"]["t_final"] = 20.0;
  const std::string e = error_building(s);
  EXPECT_EQ(e.rfind("reference: its position or a derivative reaches", 0), 0u) << e;
  // Large but representable references build.
  for (const auto& [name, key] : {std::pair{"figure8", "A"}, std::pair{"paper_circle", "radius"}}) {
    json j = short_scenario(name);
    j["reference"][key] = 1e6;
    EXPECT_EQ(error_building(j), "") << name;
  }
}

class ReferenceScaleCli : public test::TempDirTest {};

TEST_F(ReferenceScaleCli, SimulateWithFigure8AOf1e308ExitsWith2NamingTheKeyAndWritesNothing) {
  const fs::path out = root_ / "f8";
  const auto r = run_cli({"simulate", test::source_path("scenarios/figure8.json"), "--set", "reference.A=1e308",
                          "--set", "simulation.t_final=2", "--out", out.string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("reference.A: "), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace usv
