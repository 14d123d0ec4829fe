// One scenario run written to an output folder: trajectory.csv, metrics.json and
// the fully resolved scenario.json (enough to repeat the run).
#pragma once

#include <string>

#include "analysis/metrics.hpp"
#include "experiments/sim/scenario.hpp"
#include "experiments/sim/simulation.hpp"

namespace usv {

struct RunOutcome {
  RunStatus status;
  RunMetrics metrics;
  json metrics_json;
  json resolved_scenario;
};

struct RunOptions {
  bool write_trajectory = true;
  bool force = false;  // skip the output-size checks (check_output_size)
  bool progress = false;
  std::string progress_label = "simulate";
};

// trajectory.csv size guard: about kTrajectoryBytesPerRow bytes per output row
// (t_final / output_interval + 1 rows). Refused as bad input (naming
// simulation.output_interval) when the estimate exceeds kMaxTrajectoryBytes
// (2 GB) or the free space of the output folder's file system; --force lifts
// both checks.
constexpr double kTrajectoryBytesPerRow = 600;  // measured: 581 bytes per row for paper_straight
constexpr double kMaxTrajectoryBytes = 2e9;
double estimated_trajectory_rows(const SimulationParams& sim);
// Free bytes for an unprivileged writer in the file system that holds `dir`
// (or its nearest existing parent); negative if unknown.
double free_bytes(const std::string& dir);
void check_output_size(const Scenario& s, const std::string& out_dir);

// Builds the scenario first (bad input throws InputError before anything is
// created), then runs it and commits all files at once.
RunOutcome run_to_dir(const json& scenario_json, const std::string& out_dir, const RunOptions& opt = {});

// Runs without writing anything; metrics only, and the samples to `also` when
// given (the Python module's in-memory trajectory).
RunOutcome run_in_memory(const Scenario& s, SampleSink* also = nullptr);

}  // namespace usv
