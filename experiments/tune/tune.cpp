// `usvbench tune`: the optimisation loop. Evaluation 0 is the start; then the
// optimiser (experiments/tune/optimizer.hpp) runs over every combination of the
// discrete choices, each evaluation answered from the journal while resuming,
// from memory for a repeated point, or simulated on the training draws
// (draws.cpp). Under usvbench-mpi every rank runs this same loop with the
// same seed and data, so every rank asks for the same candidates; only the
// writer process writes the journal and the outputs and prints progress.
//
// SIGINT/SIGTERM (core/interrupt.hpp, the one mechanism of every command):
// the evaluation in flight stops (its simulations check the flag), every
// finished evaluation is in the journal, no outputs are written, and the CLI
// exits 130/143; --resume continues. A signal during the final re-runs on the
// training and test draws ends the same way.
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>

#include "core/interrupt.hpp"
#include "experiments/exec/task_distributor.hpp"
#include "experiments/io/progress.hpp"
#include "experiments/tune/internal.hpp"

namespace usv {

namespace fs = std::filesystem;
using namespace tune_detail;

std::vector<std::vector<double>> discrete_combinations(const TuneSpec& s) {
  std::vector<std::vector<double>> combos = {{}};
  for (const auto& d : s.discrete) {
    std::vector<std::vector<double>> next;
    for (const auto& c : combos)
      for (const auto& t : d.choices) {
        auto e = c;
        for (const auto& v : t) e.push_back(v.get<double>());
        next.push_back(e);
      }
    combos = next;
  }
  return combos;
}

TuneResult tune(const TuneSpec& s, const TuneOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  TaskDistributor& dist = task_distributor(opt.threads);
  const bool writer = dist.is_writer();
  const OptimizerSettings& o = s.optimizer;
  TuneRun run;
  run.header = header_line(s);
  run.fingerprint = tune_fingerprint(s);

  if (writer) fs::create_directories(opt.out);
  const std::string journal_path = opt.out + "/tune.journal.csv";

  // Resume: the rows of an earlier run with the same setup (read by every process
  // before anyone writes: the writer rewrites the journal only after the barrier).
  JournalContents journal;
  std::vector<double> norm;
  if (opt.resume && fs::exists(journal_path)) {
    journal = read_tune_journal(journal_path, s, run.fingerprint);
    run.norms = journal.norms;
    norm = values(run.norms);
  }
  dist.barrier();
  JournalWriter jout;

  const std::vector<double> tf_train = t_finals(s.train);
  std::vector<Row>& rows = run.rows;
  std::map<std::vector<double>, Row> cache;
  std::size_t replay = 0;
  long best_index = -1;
  double best_value = 0;
  const long total = o.budget + 1;
  ProgressBar bar("tune", opt.progress && writer);
  char best_note[48];
  auto progress = [&] {
    std::snprintf(best_note, sizeof best_note, "best %.6g", best_value);
    bar.update(static_cast<double>(rows.size()), static_cast<double>(total), best_note);
  };

  // One evaluation: from the journal while replaying, else simulated (or a repeat of an earlier point).
  auto evaluate = [&](const std::vector<double>& x, const std::string& phase) -> double {
    throw_if_interrupted();  // also between evaluations answered without a simulation
    Row r;
    if (replay < journal.rows.size()) {
      const Row& j = journal.rows[replay];
      if (j.phase != phase || j.x.size() != x.size() ||
          std::memcmp(j.x.data(), x.data(), x.size() * sizeof(double)) != 0)
        throw std::runtime_error("--resume: evaluation " + std::to_string(rows.size()) +
                                 " differs from the journal (not reproducible?); remove " + journal_path);
      r = j;
      ++replay;
      ++run.replayed;
    } else if (auto it = cache.find(x); it != cache.end()) {
      r = it->second;
      r.phase = phase;
      r.wall = 0;
    } else {
      const auto w0 = std::chrono::steady_clock::now();
      const auto m = run_draws(s, s.train, x, opt.threads);
      if (run.norms.empty()) {  // the start: it defines the normalisers
        run.norms = normalisers_from(s, m);
        norm = values(run.norms);
      }
      r.score = score_metrics(s, norm, m, tf_train);
      r.x = x;
      r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    }
    r.x = x;
    r.phase = phase;
    r.evaluation = static_cast<long>(rows.size());
    if (writer) {
      if (!jout.is_open()) jout.open(journal_path, run.fingerprint, run.norms, run.header, journal.rows);
      if (r.evaluation >= static_cast<long>(journal.rows.size())) jout.append(r);
    }
    cache.emplace(x, r);
    if (best_index < 0 || r.score.objective < best_value) {
      best_index = r.evaluation;
      best_value = r.score.objective;
    }
    rows.push_back(r);
    progress();
    return r.score.objective;
  };

  // Evaluation 0: the start (base values; the discrete keys as in the base).
  for (const auto& p : s.params) run.start.push_back(p.start);
  for (const auto& d : s.discrete)
    for (const auto& k : d.keys) run.start.push_back(json_at(s.base, k)->get<double>());
  evaluate(run.start, "start");
  // A finished draw scores at most P: a start at or above P has every draw at that cap (or diverged).
  if (writer && rows.back().score.objective >= s.divergence_penalty)
    std::fprintf(stderr,
                 "tune: warning: the start scores %.6g >= objective.divergence_penalty %.6g (%d of %zu training draws "
                 "diverged, the others at the cap): the objective may not tell candidates apart; lower the weights, "
                 "raise the scales or loosen the constraints\n",
                 rows.back().score.objective, s.divergence_penalty, rows.back().score.diverged, s.train.size());

  // Outer loop over every combination of the discrete choices; the budget is split evenly.
  const std::vector<std::vector<double>> combos = discrete_combinations(s);
  const auto stop_wanted = [&] {
    return interrupted() || (opt.stop_after > 0 && static_cast<long>(rows.size()) >= opt.stop_after);
  };
  bool stopped = stop_wanted();
  const long nc = static_cast<long>(combos.size());
  for (long k = 0; k < nc && !stopped; ++k) {
    OptimizerSettings ok = o;
    ok.budget = o.budget / nc + (k < o.budget % nc ? 1 : 0);
    ok.seed = o.seed + 1000 * static_cast<std::uint64_t>(k);
    if (ok.budget <= 0) continue;
    const auto& combo = combos[static_cast<std::size_t>(k)];
    const auto r = optimize(
        s.params, ok,
        [&](const std::vector<double>& xc, const std::string& phase) {
          std::vector<double> x = xc;
          x.insert(x.end(), combo.begin(), combo.end());
          return evaluate(x, phase);
        },
        stop_wanted);
    for (const auto& sr : r.stage_results) run.stage_results.push_back(sr);
    stopped = r.stopped;
  }
  throw_if_interrupted();  // the optimiser stopped on the signal: no outputs, exit 130/143
  bar.finish();
  if (replay < journal.rows.size())
    throw std::runtime_error("--resume: the optimiser ended before replaying the whole journal; remove " + journal_path);

  run.best_index = best_index;
  run.complete = !stopped;
  return finish_tune(s, opt, run, t0);
}

}  // namespace usv
