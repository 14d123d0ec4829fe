// `usvbench tune`: the optimisation loop. Evaluation 0 is the start; then the
// optimiser (experiments/tune/optimizer.hpp) runs over every combination of the
// discrete choices, each evaluation answered from the journal while resuming,
// from memory for a repeated point, or simulated on the training draws
// (draws.cpp). Under usvbench-mpi every rank runs this same loop with the
// same seed and data, so every rank asks for the same candidates; only the
// writer process writes the journal and the outputs and prints progress.
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>

#include "experiments/exec/task_distributor.hpp"
#include "experiments/tune/internal.hpp"

namespace usv {

namespace fs = std::filesystem;
using namespace tune_detail;

namespace {

volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void on_sigint(int) { g_interrupted = 1; }

// SIGINT sets a flag for the duration of a tune run; the previous handler comes back after.
// Not installed under MPI: there Ctrl-C ends the job and --resume completes it.
class SigintGuard {
 public:
  SigintGuard() {
    g_interrupted = 0;
    struct sigaction sa {};
    sa.sa_handler = on_sigint;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_);
  }
  ~SigintGuard() { sigaction(SIGINT, &old_, nullptr); }

 private:
  struct sigaction old_ {};
};

// Every combination of the discrete choices (one empty combination without any).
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

}  // namespace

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
  std::optional<SigintGuard> sigint;
  if (dist.processes() == 1) sigint.emplace();

  // A carriage-return line: on a terminal only (a log file or pipe gets the final summary alone).
  const bool live = opt.progress && writer && ::isatty(2);
  auto progress = [&] {
    if (!live) return;
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const long done = static_cast<long>(rows.size());
    const double rate = el > 0 ? done / el : 0.0;
    const double eta = rate > 0 ? (total - done) / rate : 0.0;
    std::fprintf(stderr, "\rtune %ld/%ld evaluations  best %.6g  %.2f eval/s  %.0fs elapsed, ETA %.0fs ", done, total,
                 best_value, rate, el, eta);
    std::fflush(stderr);
  };

  // One evaluation: from the journal while replaying, else simulated (or a repeat of an earlier point).
  auto evaluate = [&](const std::vector<double>& x, const std::string& phase) -> double {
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
    return g_interrupted != 0 || (opt.stop_after > 0 && static_cast<long>(rows.size()) >= opt.stop_after);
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
  if (live) std::fputc('\n', stderr);
  if (replay < journal.rows.size())
    throw std::runtime_error("--resume: the optimiser ended before replaying the whole journal; remove " + journal_path);

  run.best_index = best_index;
  // A SIGINT during the last evaluation ends the optimiser like a converged run: still not complete.
  run.interrupted = g_interrupted != 0;
  run.complete = !stopped && !run.interrupted;
  return finish_tune(s, opt, run, t0);
}

}  // namespace usv
