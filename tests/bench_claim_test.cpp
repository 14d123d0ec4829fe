// Claim C10 (benchmarks/bench_claim.*): the verdict follows the numbers (the
// instruction counts when they were measured, else the median times), and the
// measurement returns finite positive costs.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "benchmarks/bench_claim.hpp"

namespace usv {
namespace {

TEST(BenchClaim, VerdictFollowsTheRatioWithTheNoiseMargin) {
  EXPECT_EQ(binn_cost_verdict(80, 100), "holds");
  EXPECT_EQ(binn_cost_verdict(89.9, 100), "holds");
  EXPECT_EQ(binn_cost_verdict(91, 100), "inconclusive");
  EXPECT_EQ(binn_cost_verdict(100, 100), "inconclusive");
  EXPECT_EQ(binn_cost_verdict(109, 100), "inconclusive");
  EXPECT_EQ(binn_cost_verdict(111, 100), "does not hold");
  EXPECT_EQ(binn_cost_verdict(300, 100), "does not hold");
  // A wider margin.
  EXPECT_EQ(binn_cost_verdict(80, 100, 0.25), "inconclusive");
  EXPECT_EQ(binn_cost_verdict(130, 100, 0.25), "does not hold");
  // Nothing measured.
  EXPECT_EQ(binn_cost_verdict(std::numeric_limits<double>::quiet_NaN(), 100), "not testable");
  EXPECT_EQ(binn_cost_verdict(100, 0), "not testable");
}

TEST(BenchClaim, ClaimResultCarriesIdVerdictAndNumbers) {
  ControlCosts c;
  c.binn = {"binn_ntsm.binn/neso", 150, 140, 170, 1000, 41};
  c.exact = {"ntsm.exact/neso", 100, 95, 120, 1000, 41};
  c.filtered = {"binn_ntsm.filtered/neso", 120, 110, 130, 1000, 41};
  const DerivativeInstructions none;  // valgrind absent: the times decide
  const ClaimResult r = binn_cost_claim(c, none);
  EXPECT_EQ(r.id, "C10");
  EXPECT_EQ(r.verdict, "does not hold");
  EXPECT_NE(r.claim.find("smaller computational requirements"), std::string::npos);
  EXPECT_NE(r.numbers.find("BINN/exact = 1.500"), std::string::npos) << r.numbers;
  EXPECT_NE(r.numbers.find("ntsm.exact/neso 100 ns"), std::string::npos) << r.numbers;
  EXPECT_NE(r.numbers.find("instructions not counted"), std::string::npos) << r.numbers;
  c.binn.median_ns = 50;
  EXPECT_EQ(binn_cost_claim(c, none).verdict, "holds");
  c.binn.median_ns = 104;
  EXPECT_EQ(binn_cost_claim(c, none).verdict, "inconclusive");
}

TEST(BenchClaim, InstructionCountsDecideWhenMeasured) {
  ControlCosts c;
  c.binn = {"binn_ntsm.binn/neso", 150, 140, 170, 1000, 41};  // dearer in time ...
  c.exact = {"ntsm.exact/neso", 100, 95, 120, 1000, 41};
  c.filtered = {"binn_ntsm.filtered/neso", 120, 110, 130, 1000, 41};
  DerivativeInstructions ins;
  ins.measured = true;
  ins.binn = 1150;  // ... but 1150 / 1440 = 0.799 of the instructions
  ins.exact = 1440;
  ins.filtered = 1130;
  const ClaimResult r = binn_cost_claim(c, ins);
  EXPECT_EQ(r.verdict, "holds");
  EXPECT_NE(r.numbers.find("instructions per derivative: binn_ntsm.binn/neso 1150, ntsm.exact/neso 1440"),
            std::string::npos) << r.numbers;
  EXPECT_NE(r.numbers.find("BINN/exact = 0.799"), std::string::npos) << r.numbers;
  EXPECT_NE(r.numbers.find("BINN/exact = 1.500"), std::string::npos) << r.numbers;  // the times beside them
  ins.binn = 1500;  // 1500 / 1440 = 1.04: within the margin
  EXPECT_EQ(binn_cost_claim(c, ins).verdict, "inconclusive");
  ins.binn = 1600;  // 1.11
  EXPECT_EQ(binn_cost_claim(c, ins).verdict, "does not hold");
}

TEST(BenchClaim, MeasurementReturnsFinitePositiveCosts) {
  ControlCostOptions o;
  o.states = 100;
  o.t_final = 5;
  o.repetitions = 3;
  o.passes = 2;
  const ControlCosts c = measure_control_costs(o);
  for (const ControlCost* k : {&c.binn, &c.exact, &c.filtered}) {
    EXPECT_TRUE(std::isfinite(k->median_ns)) << k->label;
    EXPECT_GT(k->min_ns, 0.0) << k->label;
    EXPECT_LE(k->min_ns, k->median_ns) << k->label;
    EXPECT_LE(k->median_ns, k->max_ns) << k->label;
    EXPECT_EQ(k->states, 100) << k->label;
    EXPECT_EQ(k->repetitions, 3) << k->label;
  }
  EXPECT_EQ(c.binn.label, "binn_ntsm.binn/neso");
  EXPECT_EQ(c.exact.label, "ntsm.exact/neso");
  EXPECT_EQ(c.filtered.label, "binn_ntsm.filtered/neso");
  const ClaimResult r = binn_cost_claim(c, DerivativeInstructions{}, o.margin);
  EXPECT_TRUE(r.verdict == "holds" || r.verdict == "does not hold" || r.verdict == "inconclusive") << r.verdict;
}

}  // namespace
}  // namespace usv
