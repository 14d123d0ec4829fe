// `usvbench montecarlo` and `usvbench merge`: the orchestration. The jobs live
// in their own files: scheduling (exec/task_pool), the journal (journal), the
// statistics (analysis/sweep_summary), the report (analysis/sweep_report) and
// starting the figure script (core/process).
#include "experiments/montecarlo/montecarlo.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <optional>
#include <set>
#include <string_view>
#include <tuple>

#include "analysis/sweep_report.hpp"
#include "analysis/sweep_summary.hpp"
#include "core/interrupt.hpp"
#include "core/json_file.hpp"
#include "experiments/io/figures.hpp"
#include "experiments/io/journal_file.hpp"
#include "experiments/montecarlo/journal.hpp"
#include "experiments/io/output_dir.hpp"
#include "experiments/io/progress.hpp"
#include "experiments/run/run.hpp"
#include "experiments/exec/task_pool.hpp"
#include "experiments/exec/task_distributor.hpp"

namespace usv {

namespace fs = std::filesystem;

namespace {

// Runs one (run, configuration) task: its row, typed. A draw giving a
// non-physical scenario is a row with status invalid, never a crash.
JournalRow run_task(const Sweep& s, const std::string& out, long run, std::size_t c) {
  const RunDraw d = draw_run(s, run);
  const json spec = configured_scenario(s, d, c);
  std::optional<RunMetrics> metrics;
  try {
    if (run < s.keep) {
      RunOptions ro;
      ro.force = true;  // the kept trajectories were sized before the sweep started (check_kept_size)
      metrics = run_to_dir(spec, out + "/trajectories/run_" + std::to_string(run) + "/" + s.configs[c].name, ro).metrics;
    } else {
      metrics = run_in_memory(build_scenario(spec)).metrics;
    }
  } catch (const InputError&) {
    return make_journal_row(s, run, c, d, RowStatus::invalid, nullptr);
  }
  return make_journal_row(s, run, c, d, metrics->diverged ? RowStatus::diverged : RowStatus::ok, &*metrics);
}

// Writes runs.csv, the summaries, figures and report from the complete journal
// of `dir` (passes over the file, memory bounded: journal.hpp); returns
// (diverged, invalid) over all configurations.
std::pair<long, long> finalize(const std::string& dir, const Sweep& s, const TaskSpace& ts, bool figures) {
  const JournalIndex idx = index_journals({dir + "/" + kJournalFile}, s, ts);
  write_sorted_rows(dir + "/runs.csv", s, idx);
  const SweepSummary sum = summarise_journal(s, ts, idx, kSummaryBudgetBytes);
  write_file_atomic(dir + "/summary.json", summary_json(sum));
  write_file_atomic(dir + "/summary.csv", summary_csv(sum));
  write_file_atomic(dir + "/paired.json", paired_json(sum));
  write_file_atomic(dir + "/paired.csv", paired_csv(sum));
  const FigureDraw figs = figures ? draw_figures(ResultKind::montecarlo, dir) : FigureDraw{};
  Report rep = sweep_report(s.runs, s.seed, sum, figs.files);
  rep.figures_not_drawn(figs.report_note(dir));
  write_file_atomic(dir + "/report.md", rep.markdown());
  write_file_atomic(dir + "/report.html", rep.html());
  throw_if_interrupted();  // Ctrl-C while drawing: the results and report are written, exit 130/143
  long invalid = 0;
  for (const auto& c : sum.per_config) invalid += c.invalid;
  return {sum.diverged, invalid};
}

}  // namespace

void check_kept_size(const Sweep& s, long kept_runs, const std::string& out) {
  if (kept_runs <= 0) return;
  const RunDraw d0 = draw_run(s, 0);
  double bytes = 0;
  for (std::size_t c = 0; c < s.configs.size(); ++c)
    bytes += estimated_trajectory_rows(build_scenario(configured_scenario(s, d0, c)).sim) * kTrajectoryBytesPerRow;
  bytes *= static_cast<double>(kept_runs);
  const std::string what = std::to_string(kept_runs) + " runs x " + std::to_string(s.configs.size()) +
                           " configurations of trajectories, about " + format_number(std::round(bytes / 1e6)) + " MB";
  if (bytes > kMaxTrajectoryBytes)
    throw InputError("--keep: would write " + what + ", beyond the " + format_number(kMaxTrajectoryBytes / 1e9) +
                     " GB ceiling; keep fewer runs, raise simulation.output_interval, or pass --force");
  const double avail = free_bytes(out);
  if (avail >= 0 && bytes > avail)
    throw InputError("--keep: would write " + what + ", but only " + format_number(std::round(avail / 1e6)) +
                     " MB are free for " + out + "; keep fewer runs, free space, or pass --force");
}

MonteCarloResult montecarlo(const MonteCarloOptions& opt) {
  const auto start = std::chrono::steady_clock::now();
  json src = load_json_file(opt.sweep_path);
  if (opt.runs) src["runs"] = *opt.runs;
  if (opt.seed) src["seed"] = *opt.seed;
  if (opt.keep) src["keep"] = *opt.keep;
  const Sweep s = sweep_from_json(src, fs::path(opt.sweep_path).parent_path().string());
  const Shard shard{opt.shard_k, opt.shard_n};
  shard.validate();
  resolve_threads(opt.threads);  // bad --threads fails before anything is written
  if (!opt.force) {
    long kept = 0;
    for (long i = 0; i < std::min<long>(s.keep, s.runs); ++i) kept += shard.holds(i) ? 1 : 0;
    check_kept_size(s, kept, opt.out);
  }
  const TaskSpace ts = task_space(s, shard);

  // Under MPI only the writer (rank 0) touches the folder; the other ranks read
  // the journal it prepared, so that every rank derives the same task list.
  // What is done is a bitmap; the tasks to run are numbered from it (no list).
  TaskDistributor& dist = task_distributor(opt.threads);
  DoneSet done;
  if (dist.is_writer()) done = open_journal(opt.out, s, shard, opt.resume, opt.plugins);
  dist.barrier();
  if (!dist.is_writer()) done = read_done(opt.out + "/" + kJournalFile, s, shard);
  // The writer appends only after every rank has read the journal: a rank that
  // read it late would otherwise count rows of this job as done and number the
  // tasks differently (seen under load at 3 oversubscribed ranks).
  dist.barrier();
  done.freeze();
  const long total = static_cast<long>(ts.size());
  const long todo = static_cast<long>(done.todo_count());
  const long limit = opt.max_tasks >= 0 ? std::min<long>(opt.max_tasks, todo) : todo;

  // A finished row goes to the journal and is not kept.
  std::optional<JournalFile> journal;
  if (dist.is_writer()) journal.emplace(opt.out + "/" + kJournalFile);
  ProgressBar bar("montecarlo", opt.progress && dist.is_writer());
  long finished = 0;
  auto task = [&](long t) {
    const std::size_t slot = done.todo(static_cast<std::size_t>(t));
    return run_task(s, opt.out, ts.run_of(slot), ts.config_of(slot));
  };
  auto record = [&](std::string_view line) {  // one at a time: the journal writer
    journal->append(line);
    bar.update(static_cast<double>(++finished), static_cast<double>(limit));
  };
  if (dist.processes() == 1) {
    for_each_task<JournalRow>(limit, opt.threads, task, [&](long, JournalRow&& row) { record(row.line); });
  } else {
    // Between processes a row travels as its journal line, checked as a
    // journal row is (the files equal one process's).
    const std::string header = journal_header(s) + "\n";
    dist.run(limit, [&](long t) { return task(t).line; },
             [&](long, std::string&& line) {
               parse_journal(header + line + "\n", "row from a worker rank", s);
               record(line);
             });
  }
  bar.finish();
  if (journal) journal->close();

  MonteCarloResult res;
  res.tasks_total = total;
  res.tasks_run = finished;
  res.tasks_done = static_cast<long>(done.count()) + (dist.is_writer() ? finished : limit);
  if (!dist.is_writer()) {  // a worker rank holds no rows; the writer finalises
    res.finalized = res.tasks_done == total;
  } else if (res.tasks_done == total) {
    std::tie(res.diverged, res.invalid) = finalize(opt.out, s, ts, opt.figures);
    res.finalized = true;
  }
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

MonteCarloResult merge_shards(const std::vector<std::string>& dirs, const std::string& out, bool figures) {
  // The output must be a folder of its own (new, empty, or an earlier merge of the
  // same sweep), and every shard is given once, as a folder.
  for (const std::string& d : dirs) refuse_non_folder(d, "merge: shard folder");
  if (fs::exists(out + "/sweep.json") && !dirs.empty() &&
      load_json_file(out + "/sweep.json") != load_json_file(dirs[0] + "/sweep.json"))
    throw InputError("merge: --out " + out + " holds another sweep; choose a new folder");
  // Folders compared by (device, inode): one stat each, for thousands of shards.
  const auto identity = [](const std::string& d) -> std::optional<std::pair<dev_t, ino_t>> {
    struct stat st {};
    if (::stat(d.c_str(), &st) != 0) return std::nullopt;
    return std::make_pair(st.st_dev, st.st_ino);
  };
  const auto out_id = identity(out);
  std::set<std::pair<dev_t, ino_t>> seen;
  for (const std::string& d : dirs) {
    const auto id = identity(d);
    if (!id) continue;  // a missing shard folder is named when its sweep.json is read
    if (out_id && *id == *out_id)
      throw InputError("merge: --out " + out + " is one of the shard folders; choose a new folder");
    if (!seen.insert(*id).second) throw InputError("merge: shard folder " + d + " is given twice");
  }
  MergedJournal m = read_shards(dirs);
  write_merged_journal(out, m);
  MonteCarloResult res;
  res.tasks_total = m.sweep.runs * static_cast<long>(m.sweep.configs.size());
  res.tasks_done = m.index.present;
  m.index = JournalIndex{};  // the shards' index is done with; finalize indexes the merged journal
  std::tie(res.diverged, res.invalid) = finalize(out, m.sweep, task_space(m.sweep, Shard{}), figures);
  res.finalized = true;
  return res;
}

void replay_run(const std::string& dir, long run, const std::string& config) {
  const Sweep s = sweep_from_json(load_json_file(dir + "/sweep.json"), dir);
  if (run < 0 || run >= s.runs) throw InputError("--run: must lie in [0, " + std::to_string(s.runs) + ")");
  const RunDraw d = draw_run(s, run);
  bool any = false;
  for (std::size_t c = 0; c < s.configs.size(); ++c) {
    if (!config.empty() && s.configs[c].name != config) continue;
    any = true;
    run_to_dir(configured_scenario(s, d, c), dir + "/replay/run_" + std::to_string(run) + "/" + s.configs[c].name);
  }
  if (!any) throw InputError("--config: no configuration named \"" + config + "\"");
}

}  // namespace usv
