// The original fixed-state timings (Release build), kept for comparison with
// older numbers: one closed-loop derivative evaluation (plant + binn_ntsm +
// neso) and one RK4 step at one hand-made mid-run state. The registered family
// (bench_suite.hpp) times every controller x observer over recorded states and
// the whole runs (run/paper_straight/rk4 ...). Run with
//   build/benchmarks/usvbench_benchmarks --benchmark_filter=BM_ --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>

#include "core/data_dir.hpp"
#include "experiments/sim/closed_loop.hpp"
#include "integrators/rk4.hpp"

namespace {

usv::json scenario(const std::string& name) {
  return usv::load_json_file(usv::data_path("scenarios/" + name + ".json"));
}

// A state in the middle of the straight run, not a trivial one.
usv::StateVec mid_run_state(const usv::ClosedLoop& loop) {
  usv::StateVec x = loop.initial_state();
  x[0] = 300; x[1] = 35; x[2] = 0.05; x[3] = 13.5; x[4] = -0.01; x[5] = 0.001;
  x[6] = -70; x[7] = 1.5; x[8] = 0.2;
  // NESO close to the vessel, as after its transient: z1 = eta + 1 mm, z2 = J nu, z3 small.
  const int o = loop.observer_offset();
  for (int i = 0; i < 3; ++i) x[o + i] = x[i] + 1e-3;
  x[o + 3] = 13.5 * std::cos(0.05) + 0.01 * std::sin(0.05);
  x[o + 4] = 13.5 * std::sin(0.05) - 0.01 * std::cos(0.05);
  x[o + 5] = 0.001;
  x[o + 6] = 0.01; x[o + 7] = -0.002; x[o + 8] = 1e-4;
  return x;
}

void BM_ClosedLoopDerivative(benchmark::State& state) {
  const usv::Scenario s = usv::build_scenario(scenario("paper_straight"));
  const usv::ClosedLoop loop(s);
  usv::StateVec x = mid_run_state(loop), dx(loop.size());
  double t = 40.0;
  for (auto _ : state) {
    loop.derivative(t, x, dx);
    benchmark::DoNotOptimize(dx.data());
    t += 1e-9;  // defeat hoisting
  }
}
BENCHMARK(BM_ClosedLoopDerivative);

void BM_Rk4Step(benchmark::State& state) {
  const usv::Scenario s = usv::build_scenario(scenario("paper_straight"));
  const usv::ClosedLoop loop(s);
  usv::StateVec x0 = mid_run_state(loop), x = x0, k1(loop.size());
  usv::Rk4Workspace<usv::StateVec> ws(loop.size());
  auto f = [&loop](double t, const usv::StateVec& y, usv::StateVec& dy) { loop.derivative(t, y, dy); };
  for (auto _ : state) {
    x = x0;
    f(40.0, x, k1);
    usv::rk4_step(f, 40.0, 1e-3, x, k1, ws);
    benchmark::DoNotOptimize(x.data());
  }
}
BENCHMARK(BM_Rk4Step);

}  // namespace
