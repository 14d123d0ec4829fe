// Statistics of a Monte Carlo sweep: per configuration and metric, and paired
// comparisons of every configuration against the reference (the first one),
// with their CSV/JSON writers. docs/mathematics.md section 9.3.
//
// Every run counts. A metric of a run is an stats::Outcome:
//   * status ok and a finite value: finite;
//   * status ok, no value, metric with Missing::censored (settling times):
//     never (censored at +infinity);
//   * status diverged: diverged, whatever the metric reached before;
// ordered finite < never < diverged (ties within a class). Rank statistics
// (median, p5, p95, Wilcoxon signed-rank, win rate) use every such run; the
// mean, std and bootstrap CI use the finite values only and are reported next
// to the counts of never-settled and diverged runs. Left out of every
// statistic, and counted: runs whose draw gave an invalid scenario (status
// invalid) and, for Missing::absent metrics, runs where the metric is not
// defined ("undefined"); a pair is left out when either side is.
//
// Bootstrap streams (B resamples at the sweep's statistics.bootstrap level):
//   per configuration c, metric m:  rng::derive_seed(master, "bootstrap/<c>/<m>")
//   paired, c against reference r:   rng::derive_seed(master, "bootstrap-paired/<c>/<r>/<m>")
// with derive_seed(seed, name) = derive_seed(seed, hash_name(name)) of core/random.hpp.
//
// The family of the paired tests is every (configuration, metric) pair
// compared in the sweep (every in_summary metric of every configuration
// against the reference) that has at least one pair of runs; Holm's step-down
// correction is applied over that family. The writers are in
// sweep_summary_writers.cpp.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "analysis/metric_schema.hpp"
#include "analysis/statistics.hpp"

namespace usv {

enum class RowStatus { ok, diverged, invalid };
const char* row_status_name(RowStatus s);  // "ok", "diverged", "invalid"

// One (run, configuration) result, typed.
struct RunRecord {
  long run = 0;
  std::size_t config = 0;
  RowStatus status = RowStatus::ok;
  RunMetrics metrics;  // NaN where null (never reached, not defined, or invalid run)
};

// The outcome of metric m in one record; std::nullopt when left out (invalid
// run, or an undefined Missing::absent metric).
std::optional<stats::Outcome> outcome_of(const RunRecord& r, Metric m);

// The metrics summarised per configuration and compared in pairs (in_summary).
const std::vector<Metric>& summary_metrics();

struct MetricSummary {
  Metric metric{};
  long finite = 0, never = 0, diverged = 0, left_out = 0;  // left_out: invalid or undefined
  double mean = 0, std = 0;                                // finite values only; NaN if none (std: < 2)
  stats::ConfidenceInterval mean_ci;                       // bootstrap, finite values only
  std::optional<stats::Outcome> p5, median, p95;           // over finite + never + diverged
};

struct ConfigSummary {
  std::string name;
  long runs = 0, ok = 0, diverged = 0, invalid = 0;
  double divergence_rate = 0;   // diverged / (ok + diverged); NaN if no finished run
  stats::Interval divergence_wilson95;
  std::vector<MetricSummary> metrics;  // in summary_metrics() order
};

struct PairedComparison {
  std::size_t config = 0;  // compared with the reference, configuration 0
  Metric metric{};
  long pairs = 0;         // runs where both sides have an outcome
  long finite_pairs = 0;  // ... both finite (mean difference and its CI)
  long wins = 0, ties = 0, losses = 0;  // this configuration better / tied / worse
  double win_rate = 0;    // (wins + ties/2) / pairs; NaN if no pairs
  double mean_difference = 0;  // over finite pairs: config - reference
  stats::ConfidenceInterval difference_ci;
  stats::WilcoxonResult wilcoxon;  // on outcome_differences
  bool in_family = false;          // pairs > 0: tested, a member of the Holm family
  double p_holm = 0;               // Holm-adjusted over the family; NaN outside it
};

struct SweepSummary {
  std::vector<std::string> configs;
  stats::BootstrapParams bootstrap;
  std::vector<ConfigSummary> per_config;
  std::vector<PairedComparison> paired;  // configurations 1.. in order, metrics in summary order
  long family_size = 0;
  long diverged = 0;  // over all configurations
};

// records: any order; at most one per (run, configuration).
SweepSummary summarise_sweep(const std::vector<std::string>& configs, std::uint64_t master_seed,
                             const stats::BootstrapParams& bootstrap, const std::vector<const RunRecord*>& records);
SweepSummary summarise_sweep(const std::vector<std::string>& configs, std::uint64_t master_seed,
                             const stats::BootstrapParams& bootstrap, const std::vector<RunRecord>& records);

// Holm's correction over the family (the paired comparisons with in_family set):
// p_holm and family_size, in the order of s.paired.
void adjust_paired_family(SweepSummary& s);

std::string summary_json(const SweepSummary& s);  // summary.json text
std::string summary_csv(const SweepSummary& s);
std::string paired_json(const SweepSummary& s);
std::string paired_csv(const SweepSummary& s);

// The sentence the report and the JSON files use to say how failures count.
const char* failure_counting_text();

}  // namespace usv
