// Which command wrote a result folder, as told by its files: `usvbench figures`
// picks the plotting script by it, and every command refuses an output folder
// that holds another command's results, finished or not (they would be mixed
// and partly overwritten, and the other command could no longer --resume).
#pragma once

#include <optional>
#include <string>

namespace usv {

enum class ResultKind { simulate, reproduction, montecarlo, tune, bench, benchmark };
// "simulate", "reproduce", "montecarlo", "tune", "bench", "benchmark"
const char* result_kind_name(ResultKind k);

// reproduce: claims.json + runs/; montecarlo/merge: sweep.json + runs.csv;
// tune: history.csv + best.json + summary.json (written
// last, so an interrupted tune is unfinished); bench: bench.json + timing.csv;
// benchmark: design.json + per_draw.csv; simulate: metrics.json + scenario.json.
// Nothing when none matches.
std::optional<ResultKind> result_kind_of(const std::string& dir);

// The command whose results dir holds, finished or not: result_kind_of, else the
// files an unfinished run leaves in dir itself (never in a subfolder, which may
// hold another command's results): montecarlo runs.journal.csv; tune
// tune.journal.csv; benchmark design.json; reproduce runs/ (without a sweep
// journal).
struct ClaimedKind {
  ResultKind kind;
  bool finished;
};
std::optional<ClaimedKind> claimed_result_kind(const std::string& dir);

// As result_kind_of, InputError naming the folder when none matches (or it is not a folder,
// or it holds a command's unfinished results, or those of the retired `usvbench compare`).
ResultKind detect_result_kind(const std::string& dir);

// InputError (naming the folder and the other command) when dir holds the
// results, finished or not, of a command other than `mine`.
void refuse_other_results(const std::string& dir, ResultKind mine);

}  // namespace usv
