// Sampled-data control (simulation.control_period = T > 0, experiments/
// simulation.cpp run_sampled: ZOH on tau, controller/observer states by forward
// Euler at the period) converges to the continuous-time loop (RK4, controller in
// every stage) at first order in T. paper_straight over 20 s, T = 0.04 ... 0.005 s;
// the error is the largest position deviation from the continuous run over the
// output samples. Measured for the paper scenario (binn_ntsm + neso):
// 0.498, 0.254, 0.127, 0.0635 m (ratios 1.96, 2.00, 2.00).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "experiments/sim/simulation.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

class Collect final : public SampleSink {
 public:
  void on_sample(const Sample& s) override { samples.push_back(s); }
  std::vector<Sample> samples;
};

std::vector<Sample> run(json j, double control_period) {
  j["simulation"]["t_final"] = 20.0;
  j["simulation"]["control_period"] = control_period;
  const Scenario sc = build_scenario(j);
  Collect c;
  const RunStatus st = run_simulation(sc, c);
  EXPECT_FALSE(st.diverged) << st.diverged_reason;
  return c.samples;
}

struct Deviation {
  double position = 0, velocity = 0;
};

Deviation deviation(const std::vector<Sample>& a, const std::vector<Sample>& ref) {
  EXPECT_EQ(a.size(), ref.size());
  Deviation d;
  for (std::size_t i = 0; i < std::min(a.size(), ref.size()); ++i) {
    EXPECT_DOUBLE_EQ(a[i].t, ref[i].t);
    d.position = std::max(d.position, (a[i].x.eta.head<2>() - ref[i].x.eta.head<2>()).norm());
    d.velocity = std::max(d.velocity, (a[i].x.nu.head<2>() - ref[i].x.nu.head<2>()).norm());
  }
  return d;
}

// Returns the position deviations for T = 0.04, 0.02, 0.01, 0.005 s.
std::vector<double> check_first_order(const json& j, const std::string& label) {
  const auto cont = run(j, 0.0);
  std::vector<double> ep;
  std::vector<double> ev;
  for (double T : {0.04, 0.02, 0.01, 0.005}) {
    const Deviation d = deviation(run(j, T), cont);
    ep.push_back(d.position);
    ev.push_back(d.velocity);
    std::printf("%s: T = %5.3f s: max position deviation %.4g m, velocity %.4g m/s\n", label.c_str(), T,
                d.position, d.velocity);
  }
  for (std::size_t k = 1; k < ep.size(); ++k) {
    const double ratio = ep[k - 1] / ep[k];
    EXPECT_GT(ratio, 1.6) << label << ": halving T from " << 0.08 / (1 << k) << " s";
    EXPECT_LT(ratio, 2.5) << label << ": halving T from " << 0.08 / (1 << k) << " s";
    EXPECT_LT(ev[k], ev[k - 1]) << label;
  }
  return ep;
}

TEST(SampledData, PaperScenarioConvergesAtFirstOrderInThePeriod) {
  const auto ep = check_first_order(test::paper_scenario("paper_straight"), "binn_ntsm + neso");
  // The ground is the first-order ratio checked in check_first_order (the error
  // halves with T); this absolute bound at T = 5 ms is a regression value only.
  EXPECT_LT(ep.back(), 0.1);  // 5 ms: under 10 cm from the continuous-time run
}

TEST(SampledData, EveryControllerConvergesAtFirstOrderInThePeriod) {
  for (const auto& [name, desc] : controller_registry().list()) {
    json j = test::paper_scenario("paper_straight");
    j["controller"] = json{{"type", name}};
    check_first_order(j, name + " (defaults) + neso");
  }
}

}  // namespace
}  // namespace usv
