#include "experiments/io/result_kind.hpp"

#include <filesystem>

#include "core/params.hpp"

namespace usv {

namespace fs = std::filesystem;

namespace {
bool has(const std::string& dir, const char* name) {
  std::error_code ec;
  return fs::exists(fs::path(dir) / name, ec);
}
}  // namespace

const char* result_kind_name(ResultKind k) {
  switch (k) {
    case ResultKind::simulate: return "simulate";
    case ResultKind::reproduction: return "reproduce";
    case ResultKind::montecarlo: return "montecarlo";
    case ResultKind::tune: return "tune";
    case ResultKind::bench: return "bench";
    case ResultKind::benchmark: return "benchmark";
  }
  return "";
}

std::optional<ResultKind> result_kind_of(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return std::nullopt;
  if (has(dir, "claims.json") && has(dir, "runs")) return ResultKind::reproduction;
  if (has(dir, "sweep.json") && has(dir, "runs.csv")) return ResultKind::montecarlo;
  if (has(dir, "design.json") && has(dir, "per_draw.csv")) return ResultKind::benchmark;
  if (has(dir, "history.csv") && has(dir, "best.json") && has(dir, "summary.json")) return ResultKind::tune;
  if (has(dir, "bench.json") && has(dir, "timing.csv")) return ResultKind::bench;
  if (has(dir, "metrics.json") && has(dir, "scenario.json")) return ResultKind::simulate;
  return std::nullopt;
}

std::optional<ClaimedKind> claimed_result_kind(const std::string& dir) {
  if (const auto k = result_kind_of(dir)) return ClaimedKind{*k, true};
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return std::nullopt;
  if (has(dir, "runs.journal.csv")) return ClaimedKind{ResultKind::montecarlo, false};
  if (has(dir, "tune.journal.csv")) return ClaimedKind{ResultKind::tune, false};
  if (has(dir, "design.json")) return ClaimedKind{ResultKind::benchmark, false};
  if (has(dir, "runs")) return ClaimedKind{ResultKind::reproduction, false};
  return std::nullopt;
}

ResultKind detect_result_kind(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError("figures: " + dir + " is not a folder");
  if (const auto k = result_kind_of(dir)) return *k;
  if (const auto c = claimed_result_kind(dir))
    throw InputError("figures: " + dir + " holds the unfinished results of `usvbench " + result_kind_name(c->kind) +
                     "` (stopped or failed before its last output); finish it with --resume first");
  if (has(dir, "compare.json"))
    throw InputError("figures: " + dir +
                     " holds the results of `usvbench compare`, which is retired: its figures were drawn when it ran; "
                     "`usvbench benchmark` replaces it (docs/benchmark.md, \"One-task suites\")");
  throw InputError("figures: " + dir +
                   " holds no finished results of reproduce, montecarlo, merge, tune, bench or benchmark "
                   "(none of claims.json, runs.csv, history.csv, timing.csv, per_draw.csv)");
}

void refuse_other_results(const std::string& dir, ResultKind mine) {
  // The retired compare's folders (compare.json, or compare.pending of an unfinished one).
  if (has(dir, "compare.json") || has(dir, "compare.pending"))
    throw InputError("--out: " + dir + " holds the results of `usvbench compare` (retired); choose another folder "
                     "(they would be mixed and partly overwritten)");
  const auto k = claimed_result_kind(dir);
  if (k && k->kind != mine)
    throw InputError("--out: " + dir + " holds the " + (k->finished ? "" : "unfinished ") + "results of `usvbench " +
                     result_kind_name(k->kind) + "`; choose another folder (they would be mixed and partly overwritten" +
                     (k->finished ? "" : ", and it could no longer --resume") + ")");
}

}  // namespace usv
