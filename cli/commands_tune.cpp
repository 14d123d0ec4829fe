// usvbench tune (controller gains with NLopt).
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cli/commands.hpp"
#include "cli/plugins.hpp"
#include "core/io.hpp"
#include "core/params.hpp"
#include "experiments/io/output_lock.hpp"
#include "experiments/io/progress.hpp"
#include "experiments/exec/task_distributor.hpp"
#include "experiments/tune/tune.hpp"

namespace usv::cli {
namespace {

// The digests of what a tune resolves to, one per section: the files it names
// (base scenario, sweeps) and --set are in them.
std::vector<std::pair<std::string, std::string>> resolved_items(const usv::TuneSpec& s) {
  std::vector<std::pair<std::string, std::string>> items;
  for (const char* k : {"base", "parameters", "objective", "train", "test"})
    items.emplace_back(std::string("the resolved ") + k + " (with the files it names)", digest(s.source[k].dump()));
  const usv::OptimizerSettings& o = s.optimizer;
  items.emplace_back("the resolved optimizer settings",
                     o.algorithm + " " + o.polish + " " + usv::format_number(o.polish_fraction) + " " +
                         o.local_algorithm + " budget " + std::to_string(o.budget) + " " +
                         usv::format_number(o.xtol_rel) + " " + usv::format_number(o.ftol_rel) + " " +
                         usv::format_number(o.initial_step) + " " + std::to_string(o.population) + " seed " +
                         std::to_string(o.seed));
  return items;
}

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
    // The loaded plug-ins' bytes are part of the journal's fingerprint (--resume).
    if (!loaded_plugins().empty()) spec.source["plugins"] = plugin_digests();
    if (budget > 0) spec.optimizer.budget = budget;
    if (!seed.empty()) spec.optimizer.seed = usv::parse_seed(seed, "--seed");
    opt.figures = !no_figures;
    opt.progress = usv::progress_wanted();
    check_same_setup(*this, opt.threads, {file}, resolved_items(spec));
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

}  // namespace usv::cli
