// `usvbench benchmark`: the run stages (docs/benchmark.md). Before any run the
// design check refuses a held-out size at which the primary family cannot
// reach significance; then (1) the per-task normalisers: the proposed
// controller at its default gains on every task's training draws; (2) every
// controller tunes its gains on the training draws of all tasks together
// (the task-weighted mean score) from K tuning seeds, with the same objective
// and budget; the chosen gains are the seed with the best training score;
// (3) the gains of every tuning seed run on every training and held-out draw
// (common random numbers: the same draws for every controller); (4) the files
// of experiments/benchmark/analysis.hpp, the tuned scenarios and the tracks;
// (5) the statistics stage. Every stage resumes (--resume); under
// usvbench-mpi the draws of every stage are spread over the ranks and only
// the writer writes; the bytes are the same at any thread and rank count.
#pragma once

#include <string>

#include "experiments/benchmark/suite.hpp"

namespace usv {

struct BenchmarkOptions {
  std::string out;
  int threads = 0;
  bool resume = false;
  bool force = false;     // run although the design check fails (design.json says so)
  bool figures = true;
  bool progress = false;
  bool analysis = true;   // run the statistics stage (write_benchmark_analysis) at the end
};

struct BenchmarkResult {
  long runs = 0;           // simulations run by this call (replayed ones not counted)
  long replayed = 0;       // tuning evaluations and draw blocks answered from earlier files
  double smallest_p = 1;   // smallest attainable Holm-adjusted p of the primary family
  bool forced = false;
  double wall_seconds = 0;
};

// The design check: InputError naming the keys to change when the smallest
// attainable Holm-adjusted p of the primary family at heldout pairs is not
// below alpha (unless force). Returns that p.
double check_design(const Suite& s, bool force);

BenchmarkResult run_benchmark(const Suite& s, const BenchmarkOptions& opt);

}  // namespace usv
