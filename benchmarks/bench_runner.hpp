// `usvbench bench`: runs the benchmark family (bench_suite.hpp) in-process with
// the Google Benchmark library and writes, into --out:
//   bench.json   Google Benchmark's JSON; context extended with cpu_model,
//                usvbench_build_type, compiler, compiler_flags, git_commit
//   timing.csv   benchmark, controller, derivatives, observer, kind, median_ns, min_ns, max_ns, repetitions, time
//   timing.md    controller x observer tables (control update: median and min-max ns, share of a
//                1 ms / 10 ms control period; derivative; RK4 step), whole runs, scaling, Monte Carlo
//   figures/timing.png  grouped bars with min-max whiskers (analysis/plot_timing.py)
//   claim_c10.json      without --filter only: the computational claim C10 (benchmarks/bench_claim.hpp):
//                       interleaved control-update medians and, where valgrind is installed,
//                       callgrind instructions per closed-loop derivative (bench_instructions.hpp)
// Every file goes to a temporary name first and is renamed into place.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "benchmarks/bench_suite.hpp"
#include "core/params.hpp"

namespace usv::bench {

struct BenchOptions {
  std::string out;
  std::string filter;                       // Google Benchmark regex; empty = all
  int repetitions = 1;
  std::vector<std::string> benchmark_args;  // further --benchmark_* flags, passed through
  bool figures = true;
  std::string usvbench_exe;                 // run under callgrind for C10; empty: not counted
};

// Runs and writes the files; returns the number of benchmarks run. Throws
// InputError on bad options (unknown flag, a filter that matches nothing).
int run_bench(const BenchOptions& opt);

// The build facts added to the benchmark context.
std::map<std::string, std::string> build_context();

// One benchmark's timing over its repetitions, in ns (CPU time; real time for
// the multi-threaded Monte Carlo ones).
struct TimingRow {
  BenchInfo info;
  double median_ns = 0, min_ns = 0, max_ns = 0;
  int repetitions = 0;
  json counters = json::object();  // user counters, median over the repetitions
};

// From Google Benchmark's JSON; benchmarks not in `infos` are kept with kind "other".
std::vector<TimingRow> timing_rows(const json& bench_json, const std::vector<BenchInfo>& infos);
std::string timing_csv(const std::vector<TimingRow>& rows);
std::string timing_md(const std::vector<TimingRow>& rows, const json& context);

// Google Benchmark's JSON with its bare NaN/Infinity literals (e.g. the cv of a
// counter that is 0 in every repetition) replaced by null, so that it parses.
std::string sanitize_benchmark_json(const std::string& text);

// Runs argv[0] with argv (no shell) and waits; returns its exit code, -1 if it could not run.
int spawn_and_wait(const std::vector<std::string>& argv);

}  // namespace usv::bench
