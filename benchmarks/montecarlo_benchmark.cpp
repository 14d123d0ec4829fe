// Monte Carlo throughput: runs per second of the shipped sweep
// (sweeps/paper_straight_mc.json, 4 configurations, full 100 s runs) at 1 and
// 2 threads. Each iteration is a fresh sweep of 16 runs x 4 configurations
// into a temporary folder (no figures). Registered by bench_suite.cpp's
// register_all() as montecarlo/threads:1 and montecarlo/threads:2.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "core/data_dir.hpp"
#include "benchmarks/bench_suite.hpp"
#include "experiments/montecarlo/montecarlo.hpp"
#include "experiments/sim/scenario.hpp"

namespace usv::bench {

namespace {

namespace fs = std::filesystem;

void BM_MonteCarloShippedSweep(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const long runs = 16;
  usv::json s = usv::load_json_file(usv::data_path("sweeps/paper_straight_mc.json"));
  s["base"] = usv::data_path("scenarios/paper_straight.json");
  s["runs"] = runs;
  const std::string file = (fs::temp_directory_path() / ("usvbench_bench_sweep_" + std::to_string(::getpid()) + ".json")).string();
  std::ofstream(file) << s.dump();
  long tasks = 0;
  for (auto _ : state) {
    const std::string out = (fs::temp_directory_path() / ("usvbench_bench_mc_" + std::to_string(::getpid()))).string();
    fs::remove_all(out);
    usv::MonteCarloOptions o;
    o.sweep_path = file;
    o.out = out;
    o.threads = threads;
    o.figures = false;
    tasks += usv::montecarlo(o).tasks_run;
    fs::remove_all(out);
  }
  state.counters["runs_per_second"] = benchmark::Counter(static_cast<double>(tasks), benchmark::Counter::kIsRate);
  fs::remove(file);
}

}  // namespace

void register_montecarlo(std::vector<BenchInfo>& out) {
  for (int threads : {1, 2}) {
    const std::string name = "montecarlo/threads:" + std::to_string(threads);
    benchmark::RegisterBenchmark(name.c_str(), BM_MonteCarloShippedSweep)
        ->Arg(threads)
        ->Unit(benchmark::kSecond)
        ->UseRealTime()
        ->Iterations(1);
    out.push_back({name, "sweep", "-", "-", "montecarlo:" + std::to_string(threads) + "thread" +
                                                    (threads > 1 ? "s" : ""), true});
  }
}

}  // namespace usv::bench
