// One controller's tune from one tuning seed (docs/benchmark.md "Tuning"):
// NLopt (experiments/tune/optimizer.hpp) over the controller's box, each
// evaluation the training objective of all tasks together. Evaluation 0 is
// the start (the first task's values of the tuned keys). Every evaluation is
// appended to DIR/tuning/<controller>/seed<k>.journal.csv (the journal
// primitive of experiments/io/journal_file.hpp) with its point and objective
// as exact bits; --resume replays the optimiser from the same seed and answers
// every evaluation whose point matches the journal's next row from it, so a
// resumed run ends exactly where an uninterrupted one ends. Every rank of an
// MPI job runs the same loop; only the writer writes the journal.
#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/interrupt.hpp"
#include "core/io.hpp"
#include "experiments/benchmark/internal.hpp"
#include "experiments/exec/task_distributor.hpp"
#include "experiments/io/journal_file.hpp"
#include "experiments/io/progress.hpp"

namespace usv {
namespace benchmark_detail {

namespace fs = std::filesystem;

namespace {

std::string join_hex(const std::vector<double>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ";" : "") + hex_bits(v[i]);
  return s;
}

std::vector<double> split_hex(const std::string& f) {
  std::vector<double> v;
  std::stringstream in(f);
  std::string tok;
  while (std::getline(in, tok, ';')) v.push_back(from_hex_bits(tok));
  return v;
}

std::string row_line(const TuneRow& r) {
  return r.phase + "," + join_hex(r.x) + "," + hex_bits(r.objective.value) + "," + join_hex(r.objective.per_task);
}

TuneRow parse_row(const std::string& line, std::size_t nx, std::size_t nt) {
  std::stringstream in(line);
  std::string phase, x, obj, per;
  if (!std::getline(in, phase, ',') || !std::getline(in, x, ',') || !std::getline(in, obj, ',') || !std::getline(in, per))
    throw std::runtime_error("a row of fewer than 4 fields");
  TuneRow r{phase, split_hex(x), {from_hex_bits(obj), split_hex(per)}};
  if (r.x.size() != nx || r.objective.per_task.size() != nt) throw std::runtime_error("a row of the wrong length");
  return r;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw IoError("cannot read " + path);
  return ss.str();
}

}  // namespace

std::string tuning_dir(const BenchmarkOptions& opt, const Suite& s, std::size_t c) {
  return opt.out + "/tuning/" + s.controllers[c].name;
}

std::string history_name(const Suite& s, std::size_t c, long k) {
  return "tuning/" + s.controllers[c].name + "/seed" + std::to_string(k) + ".csv";
}

SeedTune tune_seed(const Suite& s, const Norms& n, std::size_t c, long k, const BenchmarkOptions& opt,
                   ProgressBar& bar, double& done, double total) {
  TaskDistributor& dist = task_distributor(opt.threads);
  const bool writer = dist.is_writer();
  const TuneSpec& spec = s.controllers[c].tune[0];
  SeedTune st;
  st.seed = s.seed + static_cast<std::uint64_t>(k);
  const std::vector<DrawRef> refs = train_refs(s);
  const std::size_t nx = tuned_keys(spec).size();

  std::string norms_text;
  for (const auto& t : n) norms_text += join_hex(t) + "|";
  const std::string head = "# usvbench benchmark tune " +
                           fnv_hex(s.source.dump() + "|" + s.controllers[c].name + "|" + std::to_string(st.seed) +
                                   "|" + norms_text) + "\n";
  const std::string path = tuning_dir(opt, s, c) + "/seed" + std::to_string(k) + ".journal.csv";
  std::vector<TuneRow> journal;
  if (opt.resume && fs::exists(path)) {
    const std::string all = read_text(path);
    std::stringstream in(all.substr(0, complete_length(all)));
    std::string line;
    if (std::getline(in, line)) {
      if (line + "\n" != head)
        throw InputError("--resume: " + path + " was written by another suite setup (fingerprint differs); "
                         "run without --resume");
      for (std::size_t lineno = 2; std::getline(in, line); ++lineno) {
        try {
          journal.push_back(parse_row(line, nx, s.tasks.size()));
        } catch (const std::exception& e) {
          throw InputError("--resume: " + path + ":" + std::to_string(lineno) + ": " + e.what());
        }
      }
    }
  }
  dist.barrier();  // every rank has read the journal before the writer rewrites it
  std::unique_ptr<JournalFile> jf;
  std::map<std::vector<double>, Objective> cache;
  std::size_t replay = 0;
  char note[96];
  // The bar counts draws (simulations), so a long evaluation shows movement; a replayed or
  // cached evaluation advances it by its draws at once.
  const double per_eval = static_cast<double>(refs.size());
  auto show = [&] {
    if (st.rows.empty())
      std::snprintf(note, sizeof note, "%s seed %ld start", s.controllers[c].name.c_str(), k);
    else
      std::snprintf(note, sizeof note, "%s seed %ld best %.6g", s.controllers[c].name.c_str(), k,
                    st.rows[st.best].objective.value);
    bar.update(done, total, note);
  };

  auto evaluate = [&](const std::vector<double>& x, const std::string& phase) -> double {
    throw_if_interrupted();
    TuneRow r{phase, x, {}};
    if (replay < journal.size()) {
      const TuneRow& j = journal[replay];
      if (j.phase != phase || std::memcmp(j.x.data(), x.data(), x.size() * sizeof(double)) != 0)
        throw std::runtime_error("--resume: evaluation " + std::to_string(st.rows.size()) + " of " + path +
                                 " differs from the journal (not reproducible?); run without --resume");
      r.objective = j.objective;
      ++replay;
      ++st.replayed;
    } else if (auto it = cache.find(x); it != cache.end()) {
      r.objective = it->second;
    } else {
      const double before = done;
      r.objective = weighted_objective(s, n, refs, run_refs(s, c, &x, refs, opt.threads, [&] {
                                         done += 1;
                                         show();
                                       }));
      done = before;  // the evaluation's draws are counted below, whatever the batch reported
      st.simulated += static_cast<long>(refs.size());
    }
    if (writer) {
      if (!jf) {
        std::string text = head;
        for (const auto& j : journal) text += row_line(j) + "\n";
        fs::create_directories(tuning_dir(opt, s, c));
        create_journal(path, text);
        jf = std::make_unique<JournalFile>(path);
      }
      if (st.rows.size() >= journal.size()) jf->append(row_line(r));
    }
    cache.emplace(x, r.objective);
    st.rows.push_back(r);
    if (r.objective.value < st.rows[st.best].objective.value) st.best = st.rows.size() - 1;
    done += per_eval;
    show();
    return r.objective.value;
  };

  const std::vector<double> start = start_gains(s, c);
  evaluate(start, "start");
  const auto combos = discrete_combinations(spec);
  const long nc = static_cast<long>(combos.size());
  const long budget = s.profile.budget;
  bool stopped = interrupted();
  for (long q = 0; q < nc && !stopped; ++q) {
    OptimizerSettings o = s.optimizer;
    o.budget = budget / nc + (q < budget % nc ? 1 : 0);
    o.seed = st.seed + 1000 * static_cast<std::uint64_t>(q);
    if (o.budget <= 0) continue;
    const auto& combo = combos[static_cast<std::size_t>(q)];
    const auto r = optimize(
        spec.params, o,
        [&](const std::vector<double>& xc, const std::string& phase) {
          std::vector<double> x = xc;
          x.insert(x.end(), combo.begin(), combo.end());
          return evaluate(x, phase);
        },
        [] { return interrupted(); });
    stopped = r.stopped;
  }
  throw_if_interrupted();
  // Evaluations the budget did not use (an early NLopt stop) still count in the bar's total.
  done += per_eval * std::max(0.0, static_cast<double>(budget + 1) - static_cast<double>(st.rows.size()));
  if (jf) jf->close();
  return st;
}

}  // namespace benchmark_detail
}  // namespace usv
