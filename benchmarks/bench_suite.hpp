// The Google Benchmark family, registered from the plug-in registries at
// start-up (benchmark::RegisterBenchmark), so a new controller or observer is
// timed with no extra code. Shared by build/benchmarks/usvbench_benchmarks and
// `usvbench bench`.
//
//   control/<controller[.mode]>/<observer>     one ClosedLoop::control (controller + observer)
//   derivative/<controller[.mode]>/<observer>  one ClosedLoop::derivative (plant + controller + observer)
//   rk4_step/<controller[.mode]>/<observer>    one RK4 step (4 derivatives + vector updates)
// each cycled over ~1000 states recorded from a paper_straight run with that
// controller/observer (recorded lazily, the first time the benchmark runs);
//   run/<scenario>/<rk4|dp5>                    a whole paper run, binn_ntsm + neso (metrics only)
//   scaling/horizon:<T>s, scaling/dt:<dt>       paper_straight RK4 at other horizons / steps
//   montecarlo/threads:<n>                      the shipped Monte Carlo sweep (montecarlo_benchmark.cpp)
#pragma once

#include <string>
#include <vector>

namespace usv::bench {

struct BenchInfo {
  std::string name;         // the Google Benchmark name
  std::string controller;   // registry name
  std::string derivatives;  // mode or "-"
  std::string observer;
  std::string kind;         // control | derivative | rk4_step | run:... | horizon:... | dt:... | montecarlo:...
  bool real_time = false;   // report real time (multi-threaded) rather than CPU time
};

// Registers the whole family once; later calls return the same list.
const std::vector<BenchInfo>& register_all();

// The per-state kinds timed for every controller x observer.
const std::vector<std::string>& per_state_kinds();

// Used by register_all(); defined in montecarlo_benchmark.cpp.
void register_montecarlo(std::vector<BenchInfo>& out);

}  // namespace usv::bench
