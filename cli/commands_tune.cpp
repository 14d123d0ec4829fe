// usvbench tune (controller gains with NLopt) and usvbench compare (every
// controller tuned on the same budget, then a held-out paired sweep).
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cli/commands.hpp"
#include "core/io.hpp"
#include "core/params.hpp"
#include "experiments/compare/compare.hpp"
#include "experiments/io/output_lock.hpp"
#include "experiments/io/progress.hpp"
#include "experiments/exec/task_distributor.hpp"
#include "experiments/tune/tune.hpp"

namespace usv::cli {
namespace {

class TuneCommand : public Command {
 public:
  std::string file;
  usv::TuneOptions opt;
  long budget = 0;
  std::string seed;
  bool no_figures = false;
  std::vector<std::string> sets;

  int run() override {
    usv::TuneSpec spec = usv::load_tune(file, sets);
    if (budget > 0) spec.optimizer.budget = budget;
    if (!seed.empty()) spec.optimizer.seed = usv::parse_seed(seed, "--seed");
    opt.figures = !no_figures;
    opt.progress = usv::progress_wanted();
    std::optional<usv::OutputLock> lock;
    if (usv::task_distributor(opt.threads).is_writer()) lock.emplace(opt.out, usv::ResultKind::tune);
    const auto r = usv::tune(spec, opt);
    std::string gains;
    const auto keys = usv::tuned_keys(spec);
    for (std::size_t i = 0; i < keys.size(); ++i)
      gains += (i ? ", " : "") + keys[i] + " = " + usv::format_number(r.best[i]);
    std::printf("tune: %ld evaluations (%ld from the journal), %.1f s; objective on train %.6g -> %.6g", r.evaluations,
                r.replayed, r.wall_seconds, r.train_start, r.train_best);
    if (r.test_start) std::printf(", on test %.6g -> %.6g", *r.test_start, *r.test_best);
    std::printf("\n  best: %s\n  report in %s/report.md\n", gains.c_str(), opt.out.c_str());
    if (!r.complete) {
      std::fprintf(stderr, "tune: stopped before the end of the budget; best-so-far written; finish with --resume\n");
      return kExitIncomplete;
    }
    return kExitOk;
  }
};

class CompareCommand : public Command {
 public:
  std::string file;
  usv::CompareOptions opt;
  long budget = 0;
  std::string seed;
  bool no_figures = false;

  int run() override {
    std::optional<long> b;
    std::optional<std::uint64_t> sd;
    if (budget > 0) b = budget;
    if (!seed.empty()) sd = usv::parse_seed(seed, "--seed");
    usv::CompareSpec spec = usv::load_compare(file, b, sd);
    opt.figures = !no_figures;
    opt.progress = usv::progress_wanted();
    std::optional<usv::OutputLock> lock;  // under usvbench-mpi only the writer rank holds the folder
    if (usv::task_distributor(opt.threads).is_writer()) lock.emplace(opt.out, usv::ResultKind::compare);
    const auto r = usv::compare(std::move(spec), opt);
    for (const auto& c : r.controllers) {
      std::printf("compare: %-10s %ld evaluations; objective on train %.6g -> %.6g", c.name.c_str(),
                  c.tune.evaluations, c.tune.train_start, c.tune.train_best);
      if (c.tune.test_start) std::printf(", on test %.6g -> %.6g", *c.tune.test_start, *c.tune.test_best);
      std::printf("\n");
    }
    if (!r.complete) {
      std::fprintf(stderr, "compare: stopped before the end of a tune; finish with --resume\n");
      return kExitIncomplete;
    }
    std::string changed;
    for (const auto& id : r.changed_claims) changed += (changed.empty() ? "" : ", ") + id;
    std::printf("compare: %.1f s; claims changing verdict under tuned gains: %s; report in %s/report.md\n",
                r.wall_seconds, changed.empty() ? "none" : changed.c_str(), opt.out.c_str());
    return kExitOk;
  }
};

}  // namespace

CommandPtr setup_tune(CLI::App& app, std::string& progress) {
  auto c = std::make_unique<TuneCommand>();
  auto* tn = c->sub =
      app.add_subcommand("tune",
                         "Tune controller gains with NLopt over training scenarios/draws (resumable); writes "
                         "best.json, history.csv, summary.json, figures/, report.md/html (docs/tuning.md)");
  tn->add_option("tune", c->file, "Tune file (JSON, docs/tuning.md)")->required();
  tn->add_option("--out,-o", c->opt.out, "Output folder")->required();
  tn->add_option("--budget", c->budget, "Evaluations (overrides optimizer.budget)")->check(integer_in(1, 1000000000L));
  tn->add_option("--threads", c->opt.threads, "Worker threads over the draws of one evaluation (0 = all cores)")
      ->check(integer_in(0, 1024));
  tn->add_option("--seed", c->seed, "NLopt seed (overrides optimizer.seed)")->check(seed_value());
  tn->add_flag("--resume", c->opt.resume, "Replay DIR/tune.journal.csv and continue where it stopped");
  tn->add_option("--set", c->sets, "Override a key of the base scenario: dotted.path=value (repeatable)")
      ->expected(1)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  tn->add_option("--stop-after", c->opt.stop_after, "Stop after this many evaluations in total (tests --resume)")
      ->check(integer_in(1, 1000000000L));
  tn->add_flag("--no-figures", c->no_figures, "Skip the tracks and matplotlib figures");
  tn->add_option("--progress", progress, kProgressHelp);
  return c;
}

CommandPtr setup_compare(CLI::App& app, std::string& progress) {
  auto c = std::make_unique<CompareCommand>();
  auto* cmp = c->sub =
      app.add_subcommand("compare",
                         "Fair comparison: every controller tunes its own gains (same objective, draws, budget), "
                         "then runs on the same held-out draws; claims re-evaluated (docs/tuning.md)");
  cmp->add_option("compare", c->file, "Compare file (JSON, docs/tuning.md)")->required();
  cmp->add_option("--out,-o", c->opt.out, "Output folder")->required();
  cmp->add_option("--budget", c->budget, "Evaluations per controller (overrides optimizer.budget)")
      ->check(integer_in(1, 1000000000L));
  cmp->add_option("--threads", c->opt.threads, "Worker threads (0 = all cores)")->check(integer_in(0, 1024));
  cmp->add_option("--seed", c->seed, "NLopt seed (overrides optimizer.seed)")->check(seed_value());
  cmp->add_flag("--resume", c->opt.resume, "Continue the tunes and the held-out sweep from their journals");
  cmp->add_flag("--no-figures", c->no_figures, "Skip the tracks and matplotlib figures");
  cmp->add_option("--progress", progress, kProgressHelp);
  return c;
}

}  // namespace usv::cli
