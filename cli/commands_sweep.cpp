// usvbench montecarlo (a sweep, a shard of one, or the replay of one run) and
// usvbench merge (shard folders into the files one process writes).
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "cli/plugins.hpp"
#include "core/interrupt.hpp"
#include "core/io.hpp"
#include "core/json_file.hpp"
#include "core/params.hpp"
#include "experiments/montecarlo/montecarlo.hpp"
#include "experiments/sweep/sweep.hpp"
#include "experiments/io/output_lock.hpp"
#include "experiments/io/progress.hpp"
#include "experiments/exec/task_distributor.hpp"

namespace usv::cli {
namespace {

class MonteCarloCommand : public Command {
 public:
  usv::MonteCarloOptions opt;
  std::string sweep_file, shard, replay_dir, replay_config, runs, threads, seed;
  long replay_index = -1;
  int keep = -1;
  bool no_figures = false;

  int run() override {
    if (!replay_dir.empty()) return replay();
    if (sweep_file.empty()) throw usv::InputError("montecarlo: give a sweep file (or --replay DIR --run i)");
    if (opt.out.empty()) opt.out = "results/" + std::filesystem::path(sweep_file).stem().string();
    opt.sweep_path = sweep_file;
    // given(), not !value.empty(): `--runs ""` is a bad value, not an absent option.
    if (given("--runs")) opt.runs = usv::parse_long(runs, 1, 1000000000L, "--runs");
    if (given("--seed")) opt.seed = usv::parse_seed(seed, "--seed");
    if (given("--threads")) opt.threads = static_cast<int>(usv::parse_long(threads, 0, 1024, "--threads"));
    if (keep >= 0) opt.keep = keep;
    if (given("--shard")) parse_shard();
    opt.figures = !no_figures;
    opt.progress = usv::progress_wanted();
    opt.plugins = plugin_digests();
    check_same_setup(*this, opt.threads, {sweep_file},
                     {{"the resolved sweep (with the files it names)", digest(usv::load_sweep(sweep_file).source.dump())}});
    // Under usvbench-mpi only the writer rank holds the folder.
    std::optional<usv::OutputLock> lock;
    if (usv::task_distributor(opt.threads).is_writer()) lock.emplace(opt.out, usv::ResultKind::montecarlo);
    const auto r = usv::montecarlo(opt);
    usv::throw_if_interrupted();
    const double rate = r.wall_seconds > 0 ? r.tasks_run / r.wall_seconds : 0.0;
    if (!r.finalized) {
      std::fprintf(stderr, "montecarlo: %ld of %ld tasks done; run again with --resume to finish\n", r.tasks_done,
                   r.tasks_total);
      return kExitIncomplete;
    }
    std::printf("montecarlo: %ld tasks (%ld run now, %.2f runs/s, %.1f s), %ld diverged, %ld invalid draws; report in "
                "%s/report.md\n",
                r.tasks_total, r.tasks_run, rate, r.wall_seconds, r.diverged, r.invalid, opt.out.c_str());
    return kExitOk;
  }

 private:
  int replay() const {
    if (replay_index < 0) throw usv::InputError("--replay needs --run i");
    // The replayed sweep is the one stored in the folder: options that would
    // change it are refused rather than silently ignored.
    if (!sweep_file.empty() || given("--seed") || given("--runs") || given("--shard") || keep >= 0 || opt.resume)
      throw usv::InputError("--replay: the sweep, its seed and runs come from " + replay_dir +
                            "/sweep.json; do not give a sweep file, --seed, --runs, --shard, --keep or --resume");
    usv::refuse_non_folder(replay_dir, "--replay");  // a FIFO or file cannot hold a sweep
    if (!std::filesystem::is_directory(replay_dir))
      throw usv::InputError("--replay: " + replay_dir + " does not exist (give the folder of a finished montecarlo)");
    const usv::OutputLock lock(replay_dir);
    usv::replay_run(replay_dir, replay_index, replay_config);
    usv::throw_if_interrupted();
    std::printf("replayed run %ld into %s/replay/run_%ld/\n", replay_index, replay_dir.c_str(), replay_index);
    return kExitOk;
  }

  // --shard k/n -> opt.shard_k, opt.shard_n.
  void parse_shard() {
    const auto slash = shard.find('/');
    const std::string bad = "--shard: expected k/n with 1 <= k <= n, e.g. 1/2 (got \"" + shard + "\")";
    if (slash == std::string::npos) throw usv::InputError(bad);
    try {
      opt.shard_n = usv::parse_long(shard.substr(slash + 1), 1, 1000000000L, "--shard");
      opt.shard_k = usv::parse_long(shard.substr(0, slash), 1, opt.shard_n, "--shard");
    } catch (const usv::InputError&) {
      throw usv::InputError(bad);
    }
  }
};

class MergeCommand : public Command {
 public:
  std::vector<std::string> dirs;
  std::string out;
  bool no_figures = false;

  int run() override {
    const usv::OutputLock lock(out, usv::ResultKind::montecarlo);
    const auto r = usv::merge_shards(dirs, out, !no_figures);
    usv::throw_if_interrupted();
    std::printf("merge: %ld rows into %s (%ld diverged, %ld invalid draws)\n", r.tasks_done, out.c_str(), r.diverged,
                r.invalid);
    return kExitOk;
  }
};

}  // namespace

CommandPtr setup_montecarlo(CLI::App& app, std::string& progress) {
  auto c = std::make_unique<MonteCarloCommand>();
  auto* mc = c->sub =
      app.add_subcommand("montecarlo",
                         "Run a Monte Carlo sweep (parallel, bit-reproducible, resumable); writes runs.csv, "
                         "summary.csv/json, paired.csv/json, figures/, report.md/html");
  mc->add_option("sweep", c->sweep_file, "Sweep file (JSON)");
  mc->add_option("--out,-o", c->opt.out, "Output folder (default results/<sweep name>)");
  mc->add_option("--runs", c->runs, "Number of runs, 1..1e9 (overrides the sweep file)");
  mc->add_option("--threads", c->threads, "Worker threads, 1..1024 (0 = all cores)");
  mc->add_option("--seed", c->seed, "Master seed, 0..18446744073709551615 (overrides the sweep file)");
  mc->add_option("--keep", c->keep, "Keep full trajectories of the first K runs")->check(integer_in(0, 1000000000L));
  mc->add_flag("--force", c->opt.force, "Skip the size check of the trajectories kept by --keep (2 GB, free space)");
  mc->add_flag("--resume", c->opt.resume, "Continue an interrupted sweep in --out: run only what is missing");
  mc->add_option("--shard", c->shard, "Run only shard k of n (every n-th run), e.g. 1/2; combine with `usvbench merge`");
  mc->add_option("--stop-after", c->opt.max_tasks, "Stop after this many (run, configuration) tasks (tests resume)")
      ->check(integer_in(0, 1000000000000L));
  mc->add_flag("--no-figures", c->no_figures, "Skip the matplotlib figures");
  mc->add_option("--progress", progress, kProgressHelp);
  mc->add_option("--replay", c->replay_dir, "Re-run one run of the sweep stored in this folder, with full trajectories");
  mc->add_option("--run", c->replay_index, "With --replay: the run index")->check(integer_in(0, 1000000000L));
  mc->add_option("--config", c->replay_config, "With --replay: only this configuration");
  return c;
}

CommandPtr setup_merge(CLI::App& app) {
  auto c = std::make_unique<MergeCommand>();
  auto* merge = c->sub =
      app.add_subcommand("merge", "Combine Monte Carlo shard folders into the files one process writes");
  merge->add_option("shards", c->dirs, "Shard output folders")->required();
  merge->add_option("--out,-o", c->out, "Output folder")->required();
  merge->add_flag("--no-figures", c->no_figures, "Skip the matplotlib figures");
  return c;
}

}  // namespace usv::cli
