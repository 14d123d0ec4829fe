// `usvbench tune`: gain tuning by NLopt over a training set of scenarios, with
// a held-out test set (docs/tuning.md). The tune file names the base scenario
// and controller, the parameters (dotted scenario keys with bounds and scale,
// or discrete choices searched in an outer loop), the objective (a weighted sum
// of schema metrics normalised at the start gains, plus divergence, censoring
// and constraint penalties), the training and test draws and the algorithm.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "analysis/metric_schema.hpp"
#include "core/params.hpp"
#include "experiments/tune/optimizer.hpp"

namespace usv {

struct DiscreteParam {
  std::vector<std::string> keys;     // e.g. controller.p1, controller.q1
  std::vector<json> choices;         // each an array of keys.size() values
};

struct ObjectiveTerm {
  Metric metric = Metric::itae;
  double weight = 1.0;
  std::optional<double> scale;  // normaliser; default: the mean at the start gains
};

struct MetricConstraint {
  Metric metric = Metric::peak_tau_u;
  double max = 0;         // metric <= max on every draw
  double weight = 100.0;  // penalty weight * (violation / |max|)^2
};

struct TuneDraw {
  std::string label;  // "scenario 0", "draw 3 (seed ...)"
  json scenario;      // base with the draw applied; the tuned keys are set on top
};

struct TuneSpec {
  json base;  // resolved base scenario (controller override and --set applied)
  std::vector<TuneParam> params;          // continuous
  std::vector<DiscreteParam> discrete;    // outer loop: every combination of their choices
  std::vector<ObjectiveTerm> terms;
  std::vector<MetricConstraint> constraints;
  double divergence_penalty = 1000.0;     // P: a diverged draw scores P * (1 + unfinished fraction)
  double censored_score = 10.0;           // a missing (never settled) metric scores weight * this
  std::vector<TuneDraw> train, test;
  OptimizerSettings optimizer;
  json source;                            // the resolved tune setup (fingerprint of the journal)
};

// Loads and checks a tune file: every error is an InputError naming the key.
// `sets` are key=value overrides of the base scenario (as `simulate --set`).
TuneSpec load_tune(const std::string& path, const std::vector<std::string>& sets = {});
TuneSpec tune_from_json(const json& j, const std::string& base_dir, const std::vector<std::string>& sets = {});

// Every tuned key, continuous then discrete, in history.csv column order.
std::vector<std::string> tuned_keys(const TuneSpec& s);
// The scenario of one draw with the tuned keys set to x (tuned_keys order).
json candidate_scenario(const TuneSpec& s, const json& draw_scenario, const std::vector<double>& x);

// One objective evaluation over a set of draws, from their metrics.
struct Score {
  double objective = 0;
  std::vector<double> terms;        // per objective term: mean over draws of weight * value / normaliser
  std::vector<double> constraints;  // per constraint: mean quadratic penalty
  double divergence = 0;            // mean divergence penalty
  int diverged = 0;                 // diverged draws
};
Score score_metrics(const TuneSpec& s, const std::vector<double>& normalisers, const std::vector<RunMetrics>& m,
                    const std::vector<double>& t_final);
// The metrics of x on `draws` (parallel over draws; deterministic at any thread count).
// One process: tasks of the run engine; under usvbench-mpi: spread over the ranks
// by the installed TaskDistributor, every rank receiving every draw's metrics.
std::vector<RunMetrics> run_draws(const TuneSpec& s, const std::vector<TuneDraw>& draws, const std::vector<double>& x,
                                  int threads);
// The same for any n scenarios (metrics only, in memory): scenario(i) must be thread-safe.
std::vector<RunMetrics> run_metrics(long n, int threads, const std::function<json(long)>& scenario);

struct TuneOptions {
  std::string out;
  int threads = 0;          // 0: all cores
  bool resume = false;
  long stop_after = 0;      // > 0: stop after this many evaluations in total (tests resume)
  bool figures = true;
  bool progress = false;
};

struct TuneResult {
  std::vector<double> start, best;  // tuned_keys order
  double train_start = 0, train_best = 0;
  std::optional<double> test_start, test_best;
  long evaluations = 0, replayed = 0;
  bool complete = true;             // false: stopped by stop_after; finish with resume (a signal throws Interrupted)
  double wall_seconds = 0;
};

// Every combination of the discrete choices of `s`, in the order of its `discrete`
// section (one empty combination when it has none); tune and benchmark run each.
std::vector<std::vector<double>> discrete_combinations(const TuneSpec& s);

TuneResult tune(const TuneSpec& s, const TuneOptions& opt);

}  // namespace usv
