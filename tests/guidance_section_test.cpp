// The scenario's `guidance` section (the virtual law's k1, k2, D and the eq. 38
// option) and the per-controller override rule of docs/scenario.md.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "controllers/virtual_law_controller.hpp"
#include "experiments/sim/scenario.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

std::string build_error(const json& j) {
  try {
    build_scenario(j);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(GuidanceSection, DefaultsAreTheSection41Gains) {
  const Scenario s = build_scenario(json::object());
  EXPECT_EQ(s.guidance.k1, 1.3);
  EXPECT_EQ(s.guidance.k2, 1.3);
  EXPECT_EQ(s.guidance.D, 5.0);
  EXPECT_EQ(s.guidance.eq38_cross_gains, "corrected");
  EXPECT_EQ(s.resolved()["guidance"], json({{"k1", 1.3}, {"k2", 1.3}, {"D", 5.0}, {"eq38_cross_gains", "corrected"}}));
}

TEST(GuidanceSection, UnknownKeyIsRejectedNamingIt) {
  const std::string e = build_error(test::with(json::object(), {"guidance.k3=1"}));
  EXPECT_NE(e.find("guidance.k3"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;
}

TEST(GuidanceSection, NonPhysicalValuesAreRejectedNamingTheKey) {
  const std::string d = build_error(test::with(json::object(), {"guidance.D=-1"}));
  EXPECT_NE(d.find("guidance.D: must be > 0"), std::string::npos) << d;
  const std::string k = build_error(test::with(json::object(), {"guidance.k2=0"}));
  EXPECT_NE(k.find("guidance.k2"), std::string::npos) << k;
  const std::string x = build_error(test::with(json::object(), {"guidance.eq38_cross_gains=swapped"}));
  EXPECT_NE(x.find("guidance.eq38_cross_gains"), std::string::npos) << x;
}

TEST(GuidanceSection, EveryControllerTypeInheritsTheScenarioGuidance) {
  for (const char* type : {"binn_ntsm", "ntsm", "smc", "nftsm"}) {
    const Scenario s = build_scenario(
        test::with(test::paper_scenario("paper_circle"), {std::string("controller.type=") + type}));
    EXPECT_FALSE(virtual_law_of(*s.controller)->overrides_guidance()) << type;
    const VirtualLawGains& g = virtual_law_of(*s.controller)->virtual_law_gains();
    EXPECT_EQ(g.k1, 1.6) << type;  // paper_circle.json guidance
    EXPECT_EQ(g.k2, 2.0) << type;
    EXPECT_EQ(g.D, 10.0) << type;
    const json c = s.resolved()["controller"];
    for (const char* key : {"k1", "k2", "D", "eq38_cross_gains"}) EXPECT_FALSE(c.contains(key)) << type << " " << key;
  }
}

TEST(GuidanceSection, AControllerLevelOverrideIsAppliedReportedAndKeptInTheResolvedSection) {
  const json j = test::with(test::paper_scenario("paper_circle"), {"controller.type=smc", "controller.k1=2.5"});
  const Scenario s = build_scenario(j);
  EXPECT_TRUE(virtual_law_of(*s.controller)->overrides_guidance());
  EXPECT_EQ(virtual_law_of(*s.controller)->guidance_overrides(), std::vector<std::string>{"k1"});
  EXPECT_EQ(virtual_law_of(*s.controller)->virtual_law_gains().k1, 2.5);
  EXPECT_EQ(virtual_law_of(*s.controller)->virtual_law_gains().k2, 2.0);  // the rest from the scenario
  const json res = s.resolved();
  EXPECT_EQ(res["controller"]["k1"].get<double>(), 2.5);
  EXPECT_FALSE(res["controller"].contains("k2"));
  EXPECT_EQ(res["guidance"]["k1"].get<double>(), 1.6);  // the scenario's own guidance is unchanged
  const Scenario again = build_scenario(res);
  EXPECT_EQ(virtual_law_of(*again.controller)->guidance_overrides(), std::vector<std::string>{"k1"});
  EXPECT_EQ(virtual_law_of(*again.controller)->virtual_law_gains().k1, 2.5);
}

TEST(GuidanceSection, AnOverrideObeysTheSameRulesNamingTheControllerKey) {
  const std::string e = build_error(test::with(json::object(), {"controller.D=-2"}));
  EXPECT_NE(e.find("controller.D: must be > 0"), std::string::npos) << e;
  const std::string n = build_error(test::with(json::object(), {"controller.type=nftsm", "controller.k1=null"}));
  EXPECT_NE(n.find("controller.k1"), std::string::npos) << n;
}

TEST(GuidanceSection, ScenarioCopiesShareThePlugInsAndOutliveTheOriginal) {
  Scenario copy;
  {
    const Scenario s = build_scenario(test::with(test::paper_scenario("paper_straight"), {"observer.type=ideal"}));
    copy = s;
    EXPECT_EQ(copy.controller.get(), s.controller.get());
  }
  // A tuner replaces the disturbance of its copy; the ideal observer built with
  // the old one co-owns it (a raw pointer would dangle here: ASan in CI).
  const Vec3 expected = copy.disturbance->eval(3.0);
  copy.disturbance.reset();
  DisturbanceEstimate est;
  copy.observer->evaluate(3.0, VesselState{}, nullptr, est, nullptr);
  EXPECT_EQ(est.tau_d_hat, expected);
}

}  // namespace
}  // namespace usv
