// What the benchmarks time: every registered controller (and every derivative
// mode it accepts) x every registered observer, each evaluated over closed-loop
// states recorded from a paper run with that controller/observer, so that the
// branches and sig()/fal() regimes are those a real run visits. Shared by the
// Google Benchmark suite (benchmarks/bench_suite.*) and the computational
// claim C10 (benchmarks/bench_claim.*); needs no benchmark library.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "experiments/sim/closed_loop.hpp"

namespace usv {

struct BenchConfig {
  std::string controller;   // registry name
  std::string derivatives;  // the controller's "derivatives" mode, "-" if it has no such key
  std::string observer;     // registry name
  // "binn_ntsm.binn" or "smc": the controller with its mode.
  std::string controller_label() const;
  // "binn_ntsm.binn/neso".
  std::string label() const { return controller_label() + "/" + observer; }
};

// The modes tried for a controller whose resolved JSON has a "derivatives" key.
const std::vector<std::string>& derivative_modes();

// controller_registry().list() x observer_registry().list(), with one entry per
// derivative mode the controller accepts (binn_ntsm: binn, exact, filtered; ntsm: exact).
std::vector<BenchConfig> bench_configs();

// `base` with this controller and observer: the base section's gains where the
// plug-in accepts them (binn_ntsm, ntsm: the paper's; neso: the paper's), the
// plug-in's own defaults otherwise ({"type": name}).
json bench_scenario_json(const BenchConfig& c, const json& base);

// A scenario and its closed loop (ClosedLoop keeps a reference to the scenario).
struct BenchLoop {
  explicit BenchLoop(const json& scenario_json);
  std::unique_ptr<Scenario> scenario;
  std::unique_ptr<ClosedLoop> loop;
};

struct RecordedStates {
  std::vector<double> t;
  std::vector<StateVec> x;  // full closed-loop states [vessel | controller | observer]
  bool diverged = false;    // the run stopped early; the states before that are kept
  std::size_t size() const { return x.size(); }
};

// Integrates the loop with RK4 at the scenario's dt over its horizon (as
// run_simulation does for rk4, continuous-time control) and keeps about `n`
// evenly spaced full states. Stops at the first non-finite or out-of-bound state.
RecordedStates record_states(const ClosedLoop& loop, int n = 1000);

}  // namespace usv
