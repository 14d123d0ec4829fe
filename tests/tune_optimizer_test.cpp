// The optimiser core of `usvbench tune` on an analytic function: a Rosenbrock
// valley in log10 coordinates with its minimum at (a, b) = (1e3, 1e5), inside
// the box [1e1, 1e5] x [1e3, 1e7] (4 decades each), started at (3e4, 2e4) like
// the paper's lambda1, lambda2. Each algorithm family must land within a stated
// tolerance (in decades) of the optimum within a stated budget.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "core/params.hpp"
#include "experiments/tune/optimizer.hpp"

namespace usv {
namespace {

std::vector<TuneParam> box() {
  return {{"a", 1e1, 1e5, true, 3e4}, {"b", 1e3, 1e7, true, 2e4}};
}

// Minimum 0 at log10 a = 3, log10 b = 5.
double rosenbrock(const std::vector<double>& x) {
  const double u = std::log10(x[0]) - 2.0, v = std::log10(x[1]) - 4.0;  // (1, 1) at the optimum
  return (1 - u) * (1 - u) + 100 * (v - u * u) * (v - u * u);
}

struct Case {
  const char* algorithm;
  const char* polish;  // "" = none
  long budget;
  double tol_decades;  // |log10 a - 3| and |log10 b - 5| below this
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.algorithm << (*c.polish ? std::string("+") + c.polish : std::string()) << ", budget " << c.budget
      << ", tolerance " << c.tol_decades << " decades";
}

class RosenbrockTest : public ::testing::TestWithParam<Case> {};

TEST_P(RosenbrockTest, FindsTheOptimumWithinBudgetAndBounds) {
  const Case c = GetParam();
  OptimizerSettings s;
  s.algorithm = c.algorithm;
  s.polish = c.polish;
  s.budget = c.budget;
  s.seed = 7;
  const auto params = box();
  long calls = 0;
  bool in_bounds = true;
  const auto r = optimize(params, s, [&](const std::vector<double>& x, const std::string&) {
    ++calls;
    for (std::size_t i = 0; i < x.size(); ++i) in_bounds = in_bounds && x[i] >= params[i].low && x[i] <= params[i].high;
    return rosenbrock(x);
  });
  EXPECT_LE(calls, c.budget);
  EXPECT_EQ(calls, r.evaluations);
  EXPECT_TRUE(in_bounds);
  EXPECT_NEAR(std::log10(r.best[0]), 3.0, c.tol_decades) << c.algorithm << "+" << c.polish << " f=" << r.best_value << " evals=" << r.evaluations << " " << r.stage_results[0];
  EXPECT_NEAR(std::log10(r.best[1]), 5.0, c.tol_decades) << c.algorithm << "+" << c.polish << " f=" << r.best_value << " evals=" << r.evaluations << " " << r.stage_results[0];
  EXPECT_DOUBLE_EQ(r.best_value, rosenbrock(r.best));
}

// The defaults (GN_CRS2_LM 60 %, then LN_BOBYQA) and every supported family.
INSTANTIATE_TEST_SUITE_P(Families, RosenbrockTest,
                         ::testing::Values(Case{"GN_CRS2_LM", "LN_BOBYQA", 400, 1e-3},  // the default pair
                                           Case{"LN_BOBYQA", "", 300, 1e-3},
                                           Case{"LN_SBPLX", "", 600, 1e-3},
                                           Case{"LN_NELDERMEAD", "", 600, 1e-3},
                                           Case{"LN_COBYLA", "", 2000, 0.05},
                                           Case{"GN_DIRECT_L", "LN_BOBYQA", 400, 1e-3},
                                           Case{"GN_ISRES", "", 4000, 0.1},
                                           Case{"GN_ESCH", "", 6000, 0.1},
                                           Case{"GN_MLSL_LDS", "", 1500, 1e-3}),
                         [](const ::testing::TestParamInfo<Case>& i) {
                           std::string n = std::string(i.param.algorithm) + (*i.param.polish ? "_polish" : "");
                           return n;
                         });

TEST(TuneOptimizer, SameSeedSameSequence) {
  OptimizerSettings s;
  s.budget = 120;
  s.seed = 3;
  std::vector<std::vector<double>> a, b;
  optimize(box(), s, [&](const std::vector<double>& x, const std::string&) { a.push_back(x); return rosenbrock(x); });
  optimize(box(), s, [&](const std::vector<double>& x, const std::string&) { b.push_back(x); return rosenbrock(x); });
  EXPECT_EQ(a, b);
  s.seed = 4;
  std::vector<std::vector<double>> c;
  optimize(box(), s, [&](const std::vector<double>& x, const std::string&) { c.push_back(x); return rosenbrock(x); });
  EXPECT_NE(a, c);
}

TEST(TuneOptimizer, StopEndsAfterTheCurrentEvaluation) {
  OptimizerSettings s;
  s.budget = 200;
  long calls = 0;
  const auto r = optimize(
      box(), s, [&](const std::vector<double>& x, const std::string&) { ++calls; return rosenbrock(x); },
      [&] { return calls >= 17; });
  EXPECT_TRUE(r.stopped);
  EXPECT_EQ(calls, 17);
  EXPECT_EQ(r.evaluations, 17);
}

TEST(TuneOptimizer, PhasesNameTheStages) {
  OptimizerSettings s;
  s.budget = 50;
  std::set<std::string> phases;
  long global = 0;
  optimize(box(), s, [&](const std::vector<double>& x, const std::string& p) {
    phases.insert(p);
    global += p == "GN_CRS2_LM";
    return rosenbrock(x);
  });
  EXPECT_EQ(phases, (std::set<std::string>{"GN_CRS2_LM", "LN_BOBYQA"}));
  EXPECT_EQ(global, 30);  // 60 % of the budget
}

TEST(TuneOptimizer, UnitMapIsLog10AndClamped) {
  const TuneParam p{"k", 1e2, 1e6, true, 1e4};
  EXPECT_DOUBLE_EQ(to_unit(p, 1e4), 0.5);
  EXPECT_DOUBLE_EQ(from_unit(p, 0.0), 1e2);
  EXPECT_DOUBLE_EQ(from_unit(p, 1.0), 1e6);
  EXPECT_NEAR(from_unit(p, 0.25), 1e3, 1e-9);
  const TuneParam q{"k", -1, 3, false, 0};
  EXPECT_DOUBLE_EQ(to_unit(q, 1), 0.5);
  EXPECT_DOUBLE_EQ(from_unit(q, 2.0), 3);
}

TEST(TuneOptimizer, UnknownAlgorithmListsValidNames) {
  try {
    check_algorithm("GN_FOO", "optimizer.algorithm");
    FAIL();
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("optimizer.algorithm"), std::string::npos);
    EXPECT_NE(m.find("LN_BOBYQA"), std::string::npos);
    EXPECT_NE(m.find("GN_CRS2_LM"), std::string::npos);
  }
}

}  // namespace
}  // namespace usv
