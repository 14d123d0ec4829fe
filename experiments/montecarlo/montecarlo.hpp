// `usvbench montecarlo`: runs a sweep in parallel (experiments/exec/task_pool.hpp),
// appends one row per (run, configuration) to a journal as runs finish
// (experiments/montecarlo/journal.hpp), and finalises runs.csv (sorted), summary
// statistics and paired comparisons (analysis/sweep_summary.hpp), figures and
// a report (analysis/sweep_report.hpp). Interrupted sweeps resume; shards
// merge into the same files a single process writes.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "experiments/sweep/sweep.hpp"

namespace usv {

struct MonteCarloOptions {
  std::string sweep_path;
  std::string out;
  std::optional<long> runs;
  std::optional<std::uint64_t> seed;
  std::optional<int> keep;
  int threads = 0;        // 0: OpenMP default; else 1..kMaxThreads (1024), otherwise InputError
  bool resume = false;
  long shard_k = 1, shard_n = 1;  // this process runs i with i % n == k - 1
  bool progress = false;
  bool figures = true;
  bool force = false;     // skip the size check of kept trajectories (check_kept_size)
  long max_tasks = -1;    // stop after this many new tasks (simulates an interruption; tests)
  json plugins = json::array();  // digests of the loaded plug-ins (cli): kept in plugins.json, checked on --resume
};

struct MonteCarloResult {
  long tasks_total = 0;    // (run, configuration) pairs of this shard
  long tasks_done = 0;     // rows in the journal now
  long tasks_run = 0;      // run by this call
  long diverged = 0;
  long invalid = 0;        // draws that gave a non-physical scenario (rows with status invalid)
  bool finalized = false;  // runs.csv etc. written
  double wall_seconds = 0;
};

MonteCarloResult montecarlo(const MonteCarloOptions& opt);

// The trajectories kept by --keep K (K runs of the shard x every configuration,
// each sized as run 0's, experiments/run/run.hpp): refused as bad input naming
// --keep when their estimate exceeds kMaxTrajectoryBytes (2 GB) in all or the
// free space of `out`'s file system. --force (opt.force) lifts the check.
void check_kept_size(const Sweep& s, long kept_runs, const std::string& out);

// Combines shard folders into `out`: the same files a single process writes.
MonteCarloResult merge_shards(const std::vector<std::string>& dirs, const std::string& out, bool figures);

// Re-runs run i of the sweep stored in `dir` and writes its full trajectories
// to dir/replay/run_<i>/<configuration>/ (all configurations, or one).
void replay_run(const std::string& dir, long run, const std::string& config);

}  // namespace usv
