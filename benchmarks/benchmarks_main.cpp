// build/benchmarks/usvbench_benchmarks: the registered family (bench_suite.hpp)
// plus the fixed-state benchmarks of closed_loop_benchmark.cpp, with the usual
// Google Benchmark flags, e.g.
//   usvbench_benchmarks --benchmark_filter='^control/' --benchmark_repetitions=10
// `usvbench bench --out DIR` runs the same family and also writes timing tables.
#include <benchmark/benchmark.h>

#include "benchmarks/bench_runner.hpp"
#include "benchmarks/bench_suite.hpp"

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  usv::bench::register_all();
  for (const auto& [k, v] : usv::bench::build_context()) benchmark::AddCustomContext(k, v);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
