// One run-loop path for every plug-in combination: every registered
// controller x observer pair (closed-loop lengths from 6 + 1 to 6 + 3 + 9)
// runs through run_simulation on RK4's inlined loop, the path chosen from the
// integrator and the control mode alone; dp5 and sampled data go through the
// Stepper interface. The path is what run_simulation reports it took.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "controllers/controller.hpp"
#include "experiments/sim/closed_loop.hpp"
#include "experiments/sim/simulation.hpp"
#include "observers/observer.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

using test::paper_scenario;

class CountingSink final : public SampleSink {
 public:
  void on_step(const StepInfo&) override { ++steps; }
  long steps = 0;
};

json pair_scenario(const std::string& controller, const std::string& observer) {
  json j = paper_scenario("paper_straight");
  j["controller"] = json{{"type", controller}};
  j["observer"] = json{{"type", observer}};
  j["simulation"]["t_final"] = 0.2;
  j["simulation"]["dt"] = 1e-3;
  j["simulation"]["output_interval"] = 0.1;
  return j;
}

TEST(RunLoopPath, EveryControllerObserverPairTakesTheOneRk4Path) {
  std::set<int> lengths;
  int pairs = 0;
  for (const auto& [controller, cdoc] : controller_registry().list()) {
    for (const auto& [observer, odoc] : observer_registry().list()) {
      const Scenario s = build_scenario(pair_scenario(controller, observer));
      const int n = ClosedLoop(s).size();
      lengths.insert(n);
      CountingSink sink;
      LoopPath path = LoopPath::stepper_interface;
      const RunStatus st = run_simulation(s, sink, {}, path);
      EXPECT_EQ(path, LoopPath::rk4_inlined) << controller << " x " << observer << " (length " << n << ")";
      EXPECT_FALSE(st.diverged) << controller << " x " << observer << ": " << st.diverged_reason;
      EXPECT_EQ(st.steps, 200) << controller << " x " << observer;
      EXPECT_EQ(sink.steps, 201) << controller << " x " << observer;
      ++pairs;
    }
  }
  EXPECT_GE(pairs, 12);
  // Not only the lengths 16 and 18 of the neso/leso pairs: ndob's and ideal's too.
  EXPECT_GE(lengths.size(), 4u);
  EXPECT_TRUE(lengths.count(7) || lengths.count(9)) << "a controller state with the ideal observer";
}

TEST(RunLoopPath, Dp5AndSampledDataGoThroughTheStepperInterface) {
  for (const char* observer : {"neso", "ndob"}) {
    json dp5 = pair_scenario("binn_ntsm", observer);
    dp5["simulation"]["integrator"] = "dp5";
    json sampled = pair_scenario("binn_ntsm", observer);
    sampled["simulation"]["control_period"] = 0.01;
    for (const json& j : {dp5, sampled}) {
      CountingSink sink;
      LoopPath path = LoopPath::rk4_inlined;
      const RunStatus st = run_simulation(build_scenario(j), sink, {}, path);
      EXPECT_EQ(path, LoopPath::stepper_interface) << j["simulation"].dump();
      EXPECT_FALSE(st.diverged) << st.diverged_reason;
      EXPECT_GT(st.steps, 0);
    }
  }
}

}  // namespace
}  // namespace usv
