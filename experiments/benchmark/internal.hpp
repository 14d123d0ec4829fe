// Internals of `usvbench benchmark` shared by its stage files (not a public interface):
//   draws.cpp     the draws as a flat list, running a controller on them, the per-draw score
//   tuning.cpp    one controller's tune from one tuning seed, with its journal (--resume)
//   outputs.cpp   design.json, per_draw.csv rows, tuning.json, tuned/, tracks/
//   benchmark.cpp the stages in order
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "analysis/metrics.hpp"
#include "experiments/benchmark/benchmark.hpp"

namespace usv {
class ProgressBar;
namespace benchmark_detail {

// One draw of one task: training (heldout false) or held-out, by index.
struct DrawRef {
  std::size_t task = 0;
  bool heldout = false;
  std::size_t index = 0;
};
// The training draws of every task, task by task; and every draw (training, then held-out, per task).
std::vector<DrawRef> train_refs(const Suite& s);
std::vector<DrawRef> all_refs(const Suite& s);
const RunDraw& draw_of(const Suite& s, const DrawRef& r);

// Per task, per objective term: the normaliser (the proposed controller at its default gains).
using Norms = std::vector<std::vector<double>>;
struct NormSource {
  std::vector<std::vector<std::string>> source;  // "start", "scale" or "fallback" (tune's rules)
};

// Controller c on the draws (gains null: the task scenario's own gains); metrics in draw order,
// the same bits at any thread and rank count (as run_metrics of experiments/tune/tune.hpp).
// on_draw (when given) is called once per finished draw, one call at a time (progress); under
// usvbench-mpi once per draw after the batch. An error in a run names the task, the draw and
// the controller.
std::vector<RunMetrics> run_refs(const Suite& s, std::size_t c, const std::vector<double>* gains,
                                 const std::vector<DrawRef>& refs, int threads,
                                 const std::function<void()>& on_draw = {});
// The score of one draw of task t (tune's J_d with the task's normalisers).
double draw_score(const Suite& s, const Norms& n, std::size_t t, const RunMetrics& m);
// The training objective: per task the mean score of its draws, then the task-weighted mean.
struct Objective {
  double value = 0;
  std::vector<double> per_task;
};
Objective weighted_objective(const Suite& s, const Norms& n, const std::vector<DrawRef>& refs,
                             const std::vector<RunMetrics>& m);

// Exact doubles in text: the 16 hex digits of the bits.
std::string hex_bits(double v);
double from_hex_bits(const std::string& h);
// FNV-1a 64 of text, in hex.
std::string fnv_hex(const std::string& text);

// One evaluation of a tune (a row of its history).
struct TuneRow {
  std::string phase;
  std::vector<double> x;
  Objective objective;
};
struct SeedTune {
  std::uint64_t seed = 0;
  std::vector<TuneRow> rows;
  std::size_t best = 0;  // index of the best row
  long replayed = 0, simulated = 0;
};
// Controller c from tuning seed s.seed + k; journal DIR/tuning/<c>/seed<k>.journal.csv.
// `bar` counts draws (simulations) over the whole tuning stage (done is advanced here, per draw).
SeedTune tune_seed(const Suite& s, const Norms& n, std::size_t c, long k, const BenchmarkOptions& opt,
                   ProgressBar& bar, double& done, double total);

// Paths of the stage files.
std::string tuning_dir(const BenchmarkOptions& opt, const Suite& s, std::size_t c);
std::string history_name(const Suite& s, std::size_t c, long k);  // relative to DIR

}  // namespace benchmark_detail
}  // namespace usv
