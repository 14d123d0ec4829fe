// usvbench benchmark: the task suite (docs/benchmark.md): every controller
// tuned on the training draws of every task from K tuning seeds, then run on
// held-out draws; leaderboard, verdicts and report. usvbench compare, retired
// in its favour, only says where the comparison went.
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>

#include "cli/commands.hpp"
#include "cli/plugins.hpp"
#include "core/params.hpp"
#include "experiments/benchmark/benchmark.hpp"
#include "experiments/exec/task_distributor.hpp"
#include "experiments/io/output_lock.hpp"
#include "experiments/io/progress.hpp"

namespace usv::cli {
namespace {

class BenchmarkCommand : public Command {
 public:
  std::string file, profile = "quick", seed;
  usv::BenchmarkOptions opt;
  long budget = 0, tuning_seeds = 0, heldout = 0;
  bool no_figures = false;

  int run() override {
    usv::SuiteOverrides o;
    o.profile = profile;
    if (budget > 0) o.budget = budget;
    if (tuning_seeds > 0) o.tuning_seeds = tuning_seeds;
    if (heldout > 0) o.heldout = heldout;
    if (!seed.empty()) o.seed = usv::parse_seed(seed, "--seed");
    usv::Suite suite = usv::load_suite(file, o);
    // The bytes of every loaded plug-in (load order) are part of the resolved suite, so of the
    // --resume fingerprint: a rebuilt plug-in does not replay the old one's results.
    if (!loaded_plugins().empty()) suite.source["plugins"] = plugin_digests();
    usv::check_design(suite, opt.force);  // before anything is written: exit 2 naming the keys
    opt.figures = !no_figures;
    opt.progress = usv::progress_wanted();
    check_same_setup(*this, opt.threads, {file}, {{"the resolved suite (with the files it names)", digest(suite.source.dump())}});
    std::optional<usv::OutputLock> lock;  // under usvbench-mpi only the writer rank holds the folder
    if (usv::task_distributor(opt.threads).is_writer()) lock.emplace(opt.out, usv::ResultKind::benchmark);
    const auto r = usv::run_benchmark(suite, opt);
    std::printf("benchmark: %zu tasks x %zu controllers, profile %s: %ld simulations (%ld stages replayed), %.1f s%s\n"
                "  smallest attainable adjusted p %.3g (alpha %.3g); results in %s\n",
                suite.tasks.size(), suite.controllers.size(), suite.profile_name.c_str(), r.runs, r.replayed,
                r.wall_seconds, r.forced ? " (--force: the design cannot conclude)" : "", r.smallest_p, suite.alpha,
                opt.out.c_str());
    return kExitOk;
  }
};

// The former equal-budget comparison of a compare file: its 8 held-out draws and
// 48-comparison family could not reach significance by construction. A one-task
// suite is the same comparison with a design check (docs/benchmark.md
// "One-task suites"); the shipped one is suites/straight.json.
class RetiredCompareCommand : public Command {
 public:
  int run() override {
    throw usv::InputError(
        "compare: retired in favour of `usvbench benchmark`: a compare file is now a one-task suite, run with a "
        "design check that refuses a held-out size which cannot reach significance; the former "
        "tuning/fair_comparison.json is suites/straight.json: usvbench benchmark suites/straight.json --out DIR "
        "(docs/benchmark.md, \"One-task suites\"); nothing was written");
  }
};

}  // namespace

CommandPtr setup_compare(CLI::App& app) {
  auto c = std::make_unique<RetiredCompareCommand>();
  c->sub = app.add_subcommand("compare",
                              "Retired: prints where the fair comparison went (usvbench benchmark "
                              "suites/straight.json, docs/benchmark.md) and exits 2");
  c->sub->allow_extras();  // whatever a former invocation passes, the same message
  return c;
}

CommandPtr setup_benchmark(CLI::App& app, std::string& progress) {
  auto c = std::make_unique<BenchmarkCommand>();
  auto* b = c->sub = app.add_subcommand(
      "benchmark",
      "Task suite: every controller tuned on every task's training draws from K seeds, then run on held-out "
      "draws; design.json, tuning.json, per_draw.csv, leaderboard, verdicts, report (docs/benchmark.md)");
  b->add_option("suite", c->file, "Suite file (JSON, docs/benchmark.md)")->required();
  b->add_option("--out,-o", c->opt.out, "Output folder")->required();
  b->add_option("--profile", c->profile, "quick or full (the sizes of the suite's profiles)");
  b->add_option("--budget", c->budget, "Evaluations per controller and tuning seed (overrides the profile)")
      ->check(integer_in(1, 1000000));
  b->add_option("--tuning-seeds", c->tuning_seeds, "Tuning seeds K (overrides the profile)")->check(integer_in(1, 1000));
  b->add_option("--heldout", c->heldout, "Held-out draws per task (overrides the profile)")->check(integer_in(1, 10000000));
  b->add_option("--threads", c->opt.threads, "Worker threads over the draws (0 = all cores)")->check(integer_in(0, 1024));
  b->add_option("--seed", c->seed, "Seed of the draws; tuning seed k is seed + k (overrides the suite's seed)")
      ->check(seed_value());
  b->add_flag("--resume", c->opt.resume, "Continue an interrupted benchmark in DIR at every stage");
  b->add_flag("--force", c->opt.force, "Run although the design check says the family cannot reach alpha");
  b->add_flag("--no-figures", c->no_figures, "Skip the figures of the report");
  b->add_option("--progress", progress, kProgressHelp);
  return c;
}

}  // namespace usv::cli
