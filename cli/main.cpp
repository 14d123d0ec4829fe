// usvbench: one executable, one subcommand per capability.
// Exit codes (README.md): 0 success, 1 other failure, 2 bad input or usage, 3 a run
// diverged, 4 sweep incomplete (--stop-after; finish with --resume), 5 output
// folder busy (another usvbench writes there), 6 I/O error (disk full, ...),
// 130 / 143 interrupted by SIGINT / SIGTERM (temporaries removed).
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

#include <CLI/CLI.hpp>

#include "controllers/controller.hpp"
#include "core/interrupt.hpp"
#include "core/io.hpp"
#include "disturbances/disturbance.hpp"
#include "experiments/compare.hpp"
#include "experiments/montecarlo.hpp"
#include "experiments/output_lock.hpp"
#include "experiments/progress.hpp"
#include "experiments/reproduce.hpp"
#include "experiments/run.hpp"
#include "experiments/task_distributor.hpp"
#include "experiments/tune.hpp"
#include "integrators/integrator.hpp"
#include "observers/observer.hpp"
#include "references/reference.hpp"
#ifdef USVBENCH_HAVE_BENCHMARKS
#include "benchmarks/bench_runner.hpp"
#endif

namespace {

constexpr int kExitOk = 0, kExitFailure = 1, kExitBadInput = 2, kExitDiverged = 3, kExitIncomplete = 4,
              kExitBusy = 5, kExitIo = 6;

template <class R>
void print_family(const char* title, const R& reg) {
  std::printf("%s:\n", title);
  for (const auto& [name, desc] : reg.list()) std::printf("  %-12s %s\n", name.c_str(), desc.c_str());
}

int cmd_list() {
  print_family("references", usv::reference_registry());
  print_family("disturbances", usv::disturbance_registry());
  print_family("controllers", usv::controller_registry());
  print_family("observers", usv::observer_registry());
  print_family("integrators", usv::integrator_registry());
  return kExitOk;
}

int cmd_simulate(const std::string& scenario_path, const std::string& out, const std::vector<std::string>& sets,
                 bool force) {
  usv::json j = usv::load_json_file(scenario_path);
  if (!j.is_object())
    throw usv::InputError(scenario_path + ": a scenario must be a JSON object (got " + std::string(j.type_name()) + ")");
  usv::apply_overrides(j, sets);
  usv::RunOptions opt;
  opt.progress = usv::progress_wanted();
  opt.force = force;
  const auto r = usv::run_to_dir(j, out, opt);
  if (r.status.diverged) {
    std::fprintf(stderr, "usvbench: run diverged at t = %.6g s (%s); results up to then are in %s\n",
                 r.status.diverged_time, r.status.diverged_reason.c_str(), out.c_str());
    return kExitDiverged;
  }
  using usv::Metric;
  const auto& m = r.metrics;
  std::printf("ok: %s -> %s  (%s %.6g %s, %s %.6g %s, %s %s, %.3f s wall)\n", scenario_path.c_str(), out.c_str(),
              usv::metric_name(Metric::iae), m[Metric::iae], usv::metric_def(Metric::iae).unit,
              usv::metric_name(Metric::final_ep), m[Metric::final_ep], usv::metric_def(Metric::final_ep).unit,
              usv::metric_name(Metric::settling_time),
              m.has(Metric::settling_time) ? (std::to_string(m[Metric::settling_time]) + " s").c_str() : "never",
              r.status.wall_seconds);
  return kExitOk;
}

}  // namespace

// usvbench-mpi compiles this file with the entry point renamed (experiments/mpi/mpi_main.cpp).
#ifndef USVBENCH_CLI_MAIN
#define USVBENCH_CLI_MAIN main
#endif
int USVBENCH_CLI_MAIN(int argc, char** argv) {
  CLI::App app{"usvbench: trajectory-tracking control of underactuated surface vessels"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "usvbench 0.1.0");
  std::string progress_opt = "auto";
  const char* progress_help = "auto (bar on a terminal, else a status line every 30 s), always (bar) or never";

  auto* list = app.add_subcommand("list", "List the registered references, disturbances, controllers, observers and integrators");

  auto* sim = app.add_subcommand("simulate", "Run one scenario file; writes trajectory.csv, metrics.json, scenario.json");
  std::string scenario, out;
  std::vector<std::string> sets;
  sim->add_option("scenario", scenario, "Scenario file (JSON)")->required();
  sim->add_option("--out,-o", out, "Output folder")->required();
  sim->add_option("--set", sets, "Override a scenario key: dotted.path=value (repeatable), "
                                 "e.g. --set controller.lambda2=2e8 --set observer.type=ideal")
      ->expected(1)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  bool sim_force = false;
  sim->add_flag("--force", sim_force, "Skip the output-size checks (trajectory.csv estimated beyond 2 GB or "
                                      "beyond the free disk space)");
  sim->add_option("--progress", progress_opt, progress_help);

  auto* defs = app.add_subcommand("defaults", "Print the fully resolved default scenario (every key with its default)");
  std::vector<std::string> def_sets;
  defs->add_option("--set", def_sets, "Choose types or values first, e.g. --set controller.type=smc")
      ->expected(1)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);

  auto* rep = app.add_subcommand("reproduce",
                                  "Run the paper's comparison (sections 4.1, 4.2, limited-actuator variants, observer "
                                  "comparison); writes runs/, summary.csv/json, claims.json, figures/, report.md/html");
  usv::ReproduceOptions ropt;
  double rep_t_final = 0;
  bool no_figures = false;
  std::string rep_threads;
  rep->add_option("--out,-o", ropt.out, "Output folder")->capture_default_str();
  rep->add_option("--t-final", rep_t_final, "Shorten every run to this horizon in s (for quick checks)")
      ->check(CLI::PositiveNumber);
  rep->add_option("--threads", rep_threads, "Worker threads, 1..1024 (0 = all cores)");
  rep->add_flag("--no-figures", no_figures, "Skip the matplotlib figures");
  bool no_robustness = false;
  rep->add_flag("--no-robustness", no_robustness,
                "Skip re-checking the claims on tau (C4-C6) with RK4 at dt/2 and DP5 at rtol = atol = 1e-8");
  rep->add_option("--progress", progress_opt, progress_help);

  auto* mc = app.add_subcommand("montecarlo",
                                 "Run a Monte Carlo sweep (parallel, bit-reproducible, resumable); writes runs.csv, "
                                 "summary.csv/json, paired.csv/json, figures/, report.md/html");
  usv::MonteCarloOptions mopt;
  std::string sweep_file, shard, replay_dir, replay_config, mc_runs, mc_threads, mc_seed;
  long replay_index = -1;
  int mc_keep = -1;
  bool mc_no_figures = false;
  mc->add_option("sweep", sweep_file, "Sweep file (JSON)");
  mc->add_option("--out,-o", mopt.out, "Output folder (default results/<sweep name>)");
  mc->add_option("--runs", mc_runs, "Number of runs, 1..1e9 (overrides the sweep file)");
  mc->add_option("--threads", mc_threads, "Worker threads, 1..1024 (0 = all cores)");
  mc->add_option("--seed", mc_seed, "Master seed, 0..18446744073709551615 (overrides the sweep file)");
  mc->add_option("--keep", mc_keep, "Keep full trajectories of the first K runs")->check(CLI::NonNegativeNumber);
  mc->add_flag("--resume", mopt.resume, "Continue an interrupted sweep in --out: run only what is missing");
  mc->add_option("--shard", shard, "Run only shard k of n (every n-th run), e.g. 1/2; combine with `usvbench merge`");
  mc->add_option("--stop-after", mopt.max_tasks, "Stop after this many (run, configuration) tasks (tests resume)")
      ->check(CLI::NonNegativeNumber);
  mc->add_flag("--no-figures", mc_no_figures, "Skip the matplotlib figures");
  mc->add_option("--progress", progress_opt, progress_help);
  mc->add_option("--replay", replay_dir, "Re-run one run of the sweep stored in this folder, with full trajectories");
  mc->add_option("--run", replay_index, "With --replay: the run index")->check(CLI::NonNegativeNumber);
  mc->add_option("--config", replay_config, "With --replay: only this configuration");

  auto* merge = app.add_subcommand("merge", "Combine Monte Carlo shard folders into the files one process writes");
  std::vector<std::string> merge_dirs;
  std::string merge_out;
  bool merge_no_figures = false;
  merge->add_option("shards", merge_dirs, "Shard output folders")->required();
  merge->add_option("--out,-o", merge_out, "Output folder")->required();
  merge->add_flag("--no-figures", merge_no_figures, "Skip the matplotlib figures");

  auto* tn = app.add_subcommand("tune",
                                 "Tune controller gains with NLopt over training scenarios/draws (resumable); writes "
                                 "best.json, history.csv, summary.json, figures/, report.md/html (docs/tuning.md)");
  std::string tune_file;
  usv::TuneOptions topt;
  long tune_budget = 0;
  long long tune_seed = -1;
  bool tune_no_figures = false;
  std::vector<std::string> tune_sets;
  tn->add_option("tune", tune_file, "Tune file (JSON, docs/tuning.md)")->required();
  tn->add_option("--out,-o", topt.out, "Output folder")->required();
  tn->add_option("--budget", tune_budget, "Evaluations (overrides optimizer.budget)")->check(CLI::PositiveNumber);
  tn->add_option("--threads", topt.threads, "Worker threads over the draws of one evaluation (0 = all cores)")
      ->check(CLI::NonNegativeNumber);
  tn->add_option("--seed", tune_seed, "NLopt seed (overrides optimizer.seed)")->check(CLI::NonNegativeNumber);
  tn->add_flag("--resume", topt.resume, "Replay DIR/tune.journal.csv and continue where it stopped");
  tn->add_option("--set", tune_sets, "Override a key of the base scenario: dotted.path=value (repeatable)")
      ->expected(1)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  tn->add_option("--stop-after", topt.stop_after, "Stop after this many evaluations in total (tests --resume)")
      ->check(CLI::PositiveNumber);
  tn->add_flag("--no-figures", tune_no_figures, "Skip the tracks and matplotlib figures");

  auto* bench = app.add_subcommand(
      "bench",
      "Time every controller x observer (control update, closed-loop derivative, RK4 step over ~1000 states "
      "recorded from a paper_straight run), whole paper runs (RK4, DP5), cost scaling and Monte Carlo "
      "throughput with Google Benchmark; writes bench.json, timing.csv, timing.md, figures/timing.png");
  std::string bench_out, bench_filter;
  int bench_reps = 1;
  bool bench_no_figures = false;
  bench->add_option("--out,-o", bench_out, "Output folder")->required();
  bench->add_option("--filter", bench_filter,
                    "Only benchmarks whose name matches this regex, e.g. '^control/' or 'binn_ntsm.binn/neso' "
                    "(names: control|derivative|rk4_step/<controller[.derivatives]>/<observer>, "
                    "run/<scenario>/<rk4|dp5>, scaling/..., montecarlo/threads:<n>)");
  bench->add_option("--repetitions", bench_reps, "Repetitions of every benchmark (median, min, max over them)")
      ->check(CLI::PositiveNumber)->capture_default_str();
  bench->add_flag("--no-figures", bench_no_figures, "Skip figures/timing.png");
  bench->allow_extras();
  bench->footer(
      "Further Google Benchmark flags are passed through, e.g. --benchmark_min_time=0.05 or "
      "--benchmark_list_tests=true. Timings on a shared machine are noisy: compare instruction counts "
      "(scripts/instructions.sh, valgrind callgrind) across versions. Warns when the build is not Release.");

  auto* cmp = app.add_subcommand("compare",
                                  "Fair comparison: every controller tunes its own gains (same objective, draws, budget), "
                                  "then runs on the same held-out draws; claims re-evaluated (docs/tuning.md)");
  std::string cmp_file;
  usv::CompareOptions copt;
  long cmp_budget = 0;
  long long cmp_seed = -1;
  bool cmp_no_figures = false;
  cmp->add_option("compare", cmp_file, "Compare file (JSON, docs/tuning.md)")->required();
  cmp->add_option("--out,-o", copt.out, "Output folder")->required();
  cmp->add_option("--budget", cmp_budget, "Evaluations per controller (overrides optimizer.budget)")
      ->check(CLI::PositiveNumber);
  cmp->add_option("--threads", copt.threads, "Worker threads (0 = all cores)")->check(CLI::NonNegativeNumber);
  cmp->add_option("--seed", cmp_seed, "NLopt seed (overrides optimizer.seed)")->check(CLI::NonNegativeNumber);
  cmp->add_flag("--resume", copt.resume, "Continue the tunes and the held-out sweep from their journals");
  cmp->add_flag("--no-figures", cmp_no_figures, "Skip the tracks and matplotlib figures");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitBadInput;
  }

  usv::install_interrupt_handlers();
  try {
    usv::set_progress_mode(usv::parse_progress_mode(progress_opt));
    if (list->parsed()) return cmd_list();
    if (sim->parsed()) {
      const usv::OutputLock lock(out);
      const int rc = cmd_simulate(scenario, out, sets, sim_force);
      usv::throw_if_interrupted();
      return rc;
    }
    if (defs->parsed()) {
      usv::json j = usv::json::object();
      usv::apply_overrides(j, def_sets);
      std::printf("%s\n", usv::build_scenario(j).resolved().dump(2).c_str());
      return kExitOk;
    }
    if (mc->parsed()) {
      if (!replay_dir.empty()) {
        if (replay_index < 0) throw usv::InputError("--replay needs --run i");
        const usv::OutputLock lock(replay_dir);
        usv::replay_run(replay_dir, replay_index, replay_config);
        usv::throw_if_interrupted();
        std::printf("replayed run %ld into %s/replay/run_%ld/\n", replay_index, replay_dir.c_str(), replay_index);
        return kExitOk;
      }
      if (sweep_file.empty()) throw usv::InputError("montecarlo: give a sweep file (or --replay DIR --run i)");
      if (mopt.out.empty()) mopt.out = "results/" + std::filesystem::path(sweep_file).stem().string();
      mopt.sweep_path = sweep_file;
      if (!mc_runs.empty()) mopt.runs = usv::parse_long(mc_runs, 1, 1000000000L, "--runs");
      if (!mc_seed.empty()) mopt.seed = usv::parse_seed(mc_seed, "--seed");
      if (!mc_threads.empty()) mopt.threads = static_cast<int>(usv::parse_long(mc_threads, 0, 1024, "--threads"));
      if (mc_keep >= 0) mopt.keep = mc_keep;
      if (!shard.empty()) {
        const auto slash = shard.find('/');
        const std::string bad = "--shard: expected k/n with 1 <= k <= n, e.g. 1/2 (got \"" + shard + "\")";
        if (slash == std::string::npos) throw usv::InputError(bad);
        try {
          mopt.shard_n = usv::parse_long(shard.substr(slash + 1), 1, 1000000000L, "--shard");
          mopt.shard_k = usv::parse_long(shard.substr(0, slash), 1, mopt.shard_n, "--shard");
        } catch (const usv::InputError&) {
          throw usv::InputError(bad);
        }
      }
      mopt.figures = !mc_no_figures;
      mopt.progress = usv::progress_wanted();
      // Under usvbench-mpi only the writer rank holds the folder.
      std::optional<usv::OutputLock> lock;
      if (usv::task_distributor(mopt.threads).is_writer()) lock.emplace(mopt.out);
      const auto r = usv::montecarlo(mopt);
      usv::throw_if_interrupted();
      const double rate = r.wall_seconds > 0 ? r.tasks_run / r.wall_seconds : 0.0;
      if (!r.finalized) {
        std::fprintf(stderr, "montecarlo: %ld of %ld tasks done; run again with --resume to finish\n", r.tasks_done,
                     r.tasks_total);
        return kExitIncomplete;
      }
      std::printf("montecarlo: %ld tasks (%ld run now, %.2f runs/s, %.1f s), %ld diverged; report in %s/report.md\n",
                  r.tasks_total, r.tasks_run, rate, r.wall_seconds, r.diverged, mopt.out.c_str());
      return kExitOk;
    }
    if (tn->parsed()) {
      usv::TuneSpec spec = usv::load_tune(tune_file, tune_sets);
      if (tune_budget > 0) spec.optimizer.budget = tune_budget;
      if (tune_seed >= 0) spec.optimizer.seed = static_cast<std::uint64_t>(tune_seed);
      topt.figures = !tune_no_figures;
      topt.progress = usv::progress_wanted();
      std::optional<usv::OutputLock> lock;
      if (usv::task_distributor(topt.threads).is_writer()) lock.emplace(topt.out);
      const auto r = usv::tune(spec, topt);
      std::string gains;
      const auto keys = usv::tuned_keys(spec);
      for (std::size_t i = 0; i < keys.size(); ++i)
        gains += (i ? ", " : "") + keys[i] + " = " + usv::format_number(r.best[i]);
      std::printf("tune: %ld evaluations (%ld from the journal), %.1f s; objective on train %.6g -> %.6g", r.evaluations,
                  r.replayed, r.wall_seconds, r.train_start, r.train_best);
      if (r.test_start) std::printf(", on test %.6g -> %.6g", *r.test_start, *r.test_best);
      std::printf("\n  best: %s\n  report in %s/report.md\n", gains.c_str(), topt.out.c_str());
      if (!r.complete) {
        std::fprintf(stderr, "tune: stopped before the end of the budget; best-so-far written; finish with --resume\n");
        return r.interrupted ? 130 : kExitIncomplete;
      }
      return kExitOk;
    }
    if (cmp->parsed()) {
      std::optional<long> b;
      std::optional<std::uint64_t> sd;
      if (cmp_budget > 0) b = cmp_budget;
      if (cmp_seed >= 0) sd = static_cast<std::uint64_t>(cmp_seed);
      usv::CompareSpec spec = usv::load_compare(cmp_file, b, sd);
      copt.figures = !cmp_no_figures;
      copt.progress = usv::progress_wanted();
      const auto r = usv::compare(std::move(spec), copt);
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
                  r.wall_seconds, changed.empty() ? "none" : changed.c_str(), copt.out.c_str());
      return kExitOk;
    }
    if (merge->parsed()) {
      const usv::OutputLock lock(merge_out);
      const auto r = usv::merge_shards(merge_dirs, merge_out, !merge_no_figures);
      usv::throw_if_interrupted();
      std::printf("merge: %ld rows into %s (%ld diverged)\n", r.tasks_done, merge_out.c_str(), r.diverged);
      return kExitOk;
    }
    if (bench->parsed()) {
#ifdef USVBENCH_HAVE_BENCHMARKS
      usv::bench::BenchOptions bo;
      bo.out = bench_out;
      bo.filter = bench_filter;
      bo.repetitions = bench_reps;
      bo.benchmark_args = bench->remaining();
      bo.figures = !bench_no_figures;
      usv::bench::run_bench(bo);
      return kExitOk;
#else
      std::fprintf(stderr, "usvbench: bench was not built (configure with -DUSVBENCH_BUILD_BENCHMARKS=ON and "
                           "libbenchmark-dev installed)\n");
      return kExitFailure;
#endif
    }
    if (rep->parsed()) {
      if (rep_t_final > 0) ropt.t_final = rep_t_final;
      if (!rep_threads.empty()) ropt.threads = static_cast<int>(usv::parse_long(rep_threads, 0, 1024, "--threads"));
      ropt.figures = !no_figures;
      ropt.robustness = !no_robustness;
      ropt.progress = usv::progress_wanted();
      const usv::OutputLock lock(ropt.out);
      const int diverged = usv::reproduce(ropt);
      usv::throw_if_interrupted();
      std::printf("reproduce: report in %s/report.md (%d run(s) diverged; see the report)\n", ropt.out.c_str(),
                  diverged);
      return kExitOk;
    }
  } catch (const usv::Interrupted& e) {
    std::fprintf(stderr, "usvbench: %s; temporaries removed\n", e.what());
    return e.exit_code();
  } catch (const usv::OutputFolderBusy& e) {
    std::fprintf(stderr, "usvbench: error: %s\n", e.what());
    return kExitBusy;
  } catch (const usv::InputError& e) {
    std::fprintf(stderr, "usvbench: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const usv::IoError& e) {
    std::fprintf(stderr, "usvbench: I/O error: %s\n", usv::printable(e.what()).c_str());
    return kExitIo;
  } catch (const std::exception& e) {
    if (const int sig = usv::interrupt_signal()) {  // a worker stopped on the signal and reported it as a failure
      std::fprintf(stderr, "usvbench: interrupted (%s)\n", usv::printable(e.what()).c_str());
      return 128 + sig;
    }
    std::fprintf(stderr, "usvbench: failure: %s\n", usv::printable(e.what()).c_str());
    return kExitFailure;
  }
  return kExitFailure;
}
