// The statistics stage of `usvbench benchmark` (docs/benchmark.md): from the
// files the runs wrote into the output folder, the leaderboard, the verdicts
// and the report. It reads only files, so a finished folder can be analysed
// again, and the run stages (experiments/benchmark/benchmark.*) and this stage
// meet at the file formats alone:
//   DIR/design.json    the resolved suite and profile, written before any run:
//                      "proposed" (controller name), "controllers" [names, proposed first],
//                      "tasks" [{"name", "weight", "train": {"draws", "seeds"},
//                                "heldout": {"draws", "seeds"}}],
//                      "tuning_seeds" [k], "budget", "alpha",
//                      "family" {"primary": [{"baseline", "task"}], "size"} ("task" may be "overall"),
//                      "smallest_attainable_adjusted_p", "forced" (bool), "normalisation" {task: {...}}
//   DIR/tuning.json    per controller: "seeds" [{"seed", "train_score", "evaluations",
//                      "parameters" {key: value}, "history" (path of its history CSV, relative to DIR)}],
//                      "chosen_seed" (best training score)
//   DIR/per_draw.csv   task, split (train | heldout), draw, draw_seed, controller, tuning_seed,
//                      score, every metric of the schema (analysis/metric_schema.hpp), status;
//                      one row per (task, split, draw, controller, tuning seed); held-out rows
//                      exist for the gains of every tuning seed
//   DIR/tracks/<task>/<controller>.csv   the trajectory of held-out draw 0 under the chosen gains
// and writes DIR/leaderboard.csv, leaderboard.json, verdicts.json, report.md and
// report.html (with figures unless figures == false), each committed whole.
// Errors: InputError for a malformed input file (naming file and key), IoError for a failed write.
#pragma once

#include <string>

namespace usv {

struct BenchmarkAnalysisOptions {
  bool figures = true;
};

void write_benchmark_analysis(const std::string& dir, const BenchmarkAnalysisOptions& opt = {});

}  // namespace usv
