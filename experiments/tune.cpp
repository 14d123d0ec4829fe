// `usvbench tune`: the evaluation loop, the journal and resume, the outputs.
#include "experiments/tune.hpp"

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <spawn.h>
#include <sys/wait.h>

#include <omp.h>

#include "analysis/report.hpp"
#include "experiments/output_dir.hpp"
#include "experiments/run.hpp"
#include "experiments/scenario.hpp"

extern char** environ;

namespace usv {

namespace fs = std::filesystem;

namespace {

// The one parallel map of the tuner: task(i) for i in [0, n) on up to `threads`
// OpenMP threads. Each task writes only its own slot, so the caller reduces in
// a fixed order and the result does not depend on the thread count.
// (To be replaced by the generic run engine of experiments/run_engine.hpp.)
void parallel_for_each(std::size_t n, int threads, const std::function<void(std::size_t)>& task) {
  std::vector<std::exception_ptr> errors(n);
  const int t = std::max(1, std::min<int>(threads > 0 ? threads : omp_get_max_threads(), static_cast<int>(n)));
#pragma omp parallel for schedule(dynamic, 1) num_threads(t)
  for (long i = 0; i < static_cast<long>(n); ++i) {
    try {
      task(static_cast<std::size_t>(i));
    } catch (...) {
      errors[static_cast<std::size_t>(i)] = std::current_exception();
    }
  }
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void on_sigint(int) { g_interrupted = 1; }

// SIGINT sets a flag for the duration of a tune run; the previous handler comes back after.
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

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

std::string hex64(std::uint64_t v) {
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
  return b;
}

struct Row {
  long evaluation = 0;
  std::string phase;
  std::vector<double> x;
  Score score;
  double wall = 0;
};

std::string header_line(const TuneSpec& s) {
  std::string h = "evaluation,phase";
  for (const auto& k : tuned_keys(s)) h += "," + k;
  h += ",objective";
  for (const auto& t : s.terms) h += std::string(",term_") + metric_name(t.metric);
  for (const auto& c : s.constraints) h += std::string(",constraint_") + metric_name(c.metric);
  h += ",divergence_penalty,diverged,wall_seconds";
  return h;
}

std::string row_line(const Row& r) {
  std::string l = std::to_string(r.evaluation) + "," + r.phase;
  for (double v : r.x) l += "," + format_number(v);
  l += "," + format_number(r.score.objective);
  for (double v : r.score.terms) l += "," + format_number(v);
  for (double v : r.score.constraints) l += "," + format_number(v);
  l += "," + format_number(r.score.divergence) + "," + std::to_string(r.score.diverged);
  char w[32];
  std::snprintf(w, sizeof w, ",%.6f", r.wall);
  return l + w;
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> f;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      f.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  f.push_back(cur);
  return f;
}

double parse_double(const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end) throw std::runtime_error("journal: bad number \"" + s + "\"");
  return v;
}

Row parse_row(const std::string& line, const TuneSpec& s) {
  const auto f = split_csv(line);
  const std::size_t nk = tuned_keys(s).size(), nt = s.terms.size(), nc = s.constraints.size();
  if (f.size() != 2 + nk + 1 + nt + nc + 3) throw std::runtime_error("journal: row with a wrong field count: " + line);
  Row r;
  std::size_t i = 0;
  r.evaluation = std::stol(f[i++]);
  r.phase = f[i++];
  for (std::size_t k = 0; k < nk; ++k) r.x.push_back(parse_double(f[i++]));
  r.score.objective = parse_double(f[i++]);
  for (std::size_t k = 0; k < nt; ++k) r.score.terms.push_back(parse_double(f[i++]));
  for (std::size_t k = 0; k < nc; ++k) r.score.constraints.push_back(parse_double(f[i++]));
  r.score.divergence = parse_double(f[i++]);
  r.score.diverged = std::stoi(f[i++]);
  r.wall = parse_double(f[i++]);
  return r;
}

struct Normaliser {
  double value = 1;
  std::string source;  // "scale", "start", "fallback"
};

std::vector<Normaliser> normalisers_from(const TuneSpec& s, const std::vector<RunMetrics>& start) {
  std::vector<Normaliser> n;
  for (const auto& t : s.terms) {
    Normaliser z;
    if (t.scale) {
      z = {*t.scale, "scale"};
    } else {
      double sum = 0;
      int cnt = 0;
      for (const auto& m : start)
        if (!m.diverged && m.has(t.metric)) {
          sum += m[t.metric];
          ++cnt;
        }
      const double mean = cnt ? sum / cnt : 0.0;
      z = (cnt && std::isfinite(mean) && mean > 0) ? Normaliser{mean, "start"} : Normaliser{1.0, "fallback"};
    }
    n.push_back(z);
  }
  return n;
}

std::vector<double> values(const std::vector<Normaliser>& n) {
  std::vector<double> v;
  for (const auto& z : n) v.push_back(z.value);
  return v;
}

std::vector<double> t_finals(const std::vector<TuneDraw>& d) {
  std::vector<double> t;
  for (const auto& e : d) t.push_back(json_at(e.scenario, "simulation.t_final")->get<double>());
  return t;
}

// Mean over the non-diverged draws of every deterministic metric (null when none has it).
json metric_means(const std::vector<RunMetrics>& m) {
  json j = json::object();
  for (const auto& def : metric_schema()) {
    if (!def.deterministic) continue;
    double sum = 0;
    int cnt = 0;
    for (const auto& r : m)
      if (!r.diverged && r.has(def.id)) {
        sum += r[def.id];
        ++cnt;
      }
    j[def.name] = cnt ? json(sum / cnt) : json(nullptr);
  }
  int div = 0;
  for (const auto& r : m) div += r.diverged ? 1 : 0;
  j["diverged_draws"] = div;
  return j;
}

// /usr/bin/python3 script dir, without a shell; the exit status (-1 if it could not start).
int spawn_python(const std::string& script, const std::string& dir) {
  std::vector<std::string> args = {USVBENCH_PYTHON, script, dir};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, USVBENCH_PYTHON, nullptr, nullptr, argv.data(), environ) != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string join_values(const std::vector<std::string>& keys, const std::vector<double>& x) {
  std::string s;
  for (std::size_t i = 0; i < keys.size(); ++i) s += (i ? ", " : "") + keys[i] + " = " + format_number(x[i]);
  return s;
}

}  // namespace

Score score_metrics(const TuneSpec& s, const std::vector<double>& norm, const std::vector<RunMetrics>& m,
                    const std::vector<double>& t_final) {
  Score sc;
  sc.terms.assign(s.terms.size(), 0.0);
  sc.constraints.assign(s.constraints.size(), 0.0);
  double total = 0;
  for (std::size_t d = 0; d < m.size(); ++d) {
    const RunMetrics& r = m[d];
    if (r.diverged) {
      const double te = r[Metric::t_end];
      const double unfinished = std::isnan(te) ? 1.0 : std::clamp((t_final[d] - te) / t_final[d], 0.0, 1.0);
      const double pen = s.divergence_penalty * (1.0 + unfinished);
      sc.divergence += pen;
      total += pen;
      ++sc.diverged;
      continue;
    }
    double draw = 0;
    for (std::size_t i = 0; i < s.terms.size(); ++i) {
      const ObjectiveTerm& t = s.terms[i];
      const double v = r[t.metric];
      const double c = std::isnan(v) ? t.weight * s.censored_score : t.weight * v / norm[i];
      sc.terms[i] += c;
      draw += c;
    }
    for (std::size_t i = 0; i < s.constraints.size(); ++i) {
      const MetricConstraint& c = s.constraints[i];
      const double v = r[c.metric];
      double pen = 0;
      if (std::isnan(v)) {
        pen = c.weight * s.censored_score;
      } else if (v > c.max) {
        const double viol = (v - c.max) / (c.max != 0 ? std::fabs(c.max) : 1.0);
        pen = c.weight * viol * viol;
      }
      sc.constraints[i] += pen;
      draw += pen;
    }
    // A finished draw never scores worse than P: a diverged one (>= P) is never preferred.
    total += std::min(draw, s.divergence_penalty);
  }
  const double n = static_cast<double>(m.size());
  for (auto& v : sc.terms) v /= n;
  for (auto& v : sc.constraints) v /= n;
  sc.divergence /= n;
  sc.objective = total / n;
  return sc;
}

std::vector<RunMetrics> run_draws(const TuneSpec& s, const std::vector<TuneDraw>& draws, const std::vector<double>& x,
                                  int threads) {
  std::vector<RunMetrics> out(draws.size());
  parallel_for_each(draws.size(), threads, [&](std::size_t i) {
    const Scenario sc = build_scenario(candidate_scenario(s, draws[i].scenario, x));
    out[i] = run_in_memory(sc).metrics;
  });
  return out;
}

TuneResult tune(const TuneSpec& s, const TuneOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto keys = tuned_keys(s);
  const std::string header = header_line(s);
  json fp = s.source;
  const OptimizerSettings& o = s.optimizer;
  fp["optimizer"] = {{"algorithm", o.algorithm}, {"polish", o.polish},       {"polish_fraction", o.polish_fraction},
                     {"local", o.local_algorithm}, {"budget", o.budget},     {"xtol_rel", o.xtol_rel},
                     {"ftol_rel", o.ftol_rel},   {"initial_step", o.initial_step}, {"population", o.population},
                     {"seed", o.seed}};
  const std::string fingerprint = hex64(fnv1a(fp.dump()));

  fs::create_directories(opt.out);
  const std::string journal_path = opt.out + "/tune.journal.csv";

  // Resume: the rows of an earlier run with the same setup.
  std::vector<Row> journal;
  std::vector<double> norm;
  std::vector<Normaliser> norms;
  if (opt.resume && fs::exists(journal_path)) {
    std::ifstream in(journal_path);
    std::string l1, l2, line;
    std::getline(in, l1);
    std::getline(in, l2);
    const std::string want = "# usvbench tune journal " + fingerprint + " normalisers ";
    if (l1.rfind(want, 0) != 0)
      throw InputError("--resume: " + journal_path + " was written by a different tune setup (fingerprint differs)");
    if (l2 != header) throw InputError("--resume: " + journal_path + " has other columns than this tune setup");
    std::stringstream ns(l1.substr(want.size()));
    std::string tok;
    while (std::getline(ns, tok, ';')) {
      const auto colon = tok.find(':');
      norms.push_back({parse_double(tok.substr(0, colon)), tok.substr(colon + 1)});
    }
    if (norms.size() != s.terms.size()) throw InputError("--resume: the journal's normalisers do not match");
    while (std::getline(in, line)) {
      if (line.empty()) continue;
      try {
        journal.push_back(parse_row(line, s));
      } catch (const std::exception&) {
        break;  // a row cut short by a kill: simulate it again
      }
    }
    norm = values(norms);
  }
  std::ofstream jout;
  // Opened at the first evaluation (the normalisers are known then). On resume the
  // replayed rows are rewritten first (atomically), so that a row torn by a kill disappears.
  auto open_journal = [&] {
    std::string ns;
    for (const auto& z : norms) ns += (ns.empty() ? "" : ";") + format_number(z.value) + ":" + z.source;
    const std::string head = "# usvbench tune journal " + fingerprint + " normalisers " + ns + "\n" + header + "\n";
    if (journal.empty()) {
      jout.open(journal_path, std::ios::binary | std::ios::trunc);
      jout << head;
    } else {
      std::string text = head;
      for (const auto& r : journal) text += row_line(r) + "\n";
      write_file_atomic(journal_path, text);
      jout.open(journal_path, std::ios::binary | std::ios::app);
    }
    jout.flush();
    if (!jout) throw std::runtime_error("cannot write " + journal_path);
  };

  const std::vector<double> tf_train = t_finals(s.train), tf_test = t_finals(s.test);
  std::vector<Row> rows;
  std::map<std::vector<double>, Row> cache;
  std::size_t replay = 0;
  long replayed = 0;
  long best_index = -1;
  double best_value = 0;
  const long total = o.budget + 1;
  SigintGuard sigint;

  auto progress = [&] {
    if (!opt.progress) return;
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
    if (replay < journal.size()) {
      const Row& j = journal[replay];
      if (j.phase != phase || j.x.size() != x.size() ||
          std::memcmp(j.x.data(), x.data(), x.size() * sizeof(double)) != 0)
        throw std::runtime_error("--resume: evaluation " + std::to_string(rows.size()) +
                                 " differs from the journal (not reproducible?); remove " + journal_path);
      r = j;
      ++replay;
      ++replayed;
    } else if (auto it = cache.find(x); it != cache.end()) {
      r = it->second;
      r.phase = phase;
      r.wall = 0;
    } else {
      const auto w0 = std::chrono::steady_clock::now();
      const auto m = run_draws(s, s.train, x, opt.threads);
      if (norms.empty()) {  // the start: it defines the normalisers
        norms = normalisers_from(s, m);
        norm = values(norms);
      }
      r.score = score_metrics(s, norm, m, tf_train);
      r.x = x;
      r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    }
    r.x = x;
    r.phase = phase;
    r.evaluation = static_cast<long>(rows.size());
    if (!jout.is_open()) open_journal();
    if (r.evaluation >= static_cast<long>(journal.size())) {
      jout << row_line(r) << "\n";
      jout.flush();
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
  std::vector<double> start;
  for (const auto& p : s.params) start.push_back(p.start);
  for (const auto& d : s.discrete)
    for (const auto& k : d.keys) start.push_back(json_at(s.base, k)->get<double>());
  evaluate(start, "start");

  // Outer loop over every combination of the discrete choices; the budget is split evenly.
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
  const auto stop_wanted = [&] {
    return g_interrupted != 0 || (opt.stop_after > 0 && static_cast<long>(rows.size()) >= opt.stop_after);
  };
  bool stopped = stop_wanted();
  std::vector<std::string> stage_results;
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
    for (const auto& sr : r.stage_results) stage_results.push_back(sr);
    stopped = r.stopped;
  }
  if (opt.progress) std::fputc('\n', stderr);
  if (replay < journal.size())
    throw std::runtime_error("--resume: the optimiser ended before replaying the whole journal; remove " + journal_path);

  // Outputs: best-so-far if stopped.
  const Row& best = rows[static_cast<std::size_t>(best_index)];
  TuneResult res;
  res.start = start;
  res.best = best.x;
  res.evaluations = static_cast<long>(rows.size());
  res.replayed = replayed;
  res.complete = !stopped;

  const auto m_train_start = run_draws(s, s.train, start, opt.threads);
  const auto m_train_best = run_draws(s, s.train, best.x, opt.threads);
  const Score sc_train_start = score_metrics(s, norm, m_train_start, tf_train);
  const Score sc_train_best = score_metrics(s, norm, m_train_best, tf_train);
  res.train_start = sc_train_start.objective;
  res.train_best = sc_train_best.objective;
  json summary = json::object();
  summary["fingerprint"] = fingerprint;
  summary["complete"] = res.complete;
  summary["evaluations"] = res.evaluations;
  summary["budget"] = o.budget;
  summary["best_evaluation"] = best_index;
  summary["best_objective_recorded"] = best.score.objective;
  summary["best_rerun_matches"] = sc_train_best.objective == best.score.objective;
  summary["algorithm"] = {{"algorithm", o.algorithm}, {"polish", o.polish}, {"seed", o.seed},
                          {"stage_results", stage_results}};
  json params = json::array();
  for (std::size_t i = 0; i < keys.size(); ++i) {
    json p = {{"key", keys[i]}, {"start", start[i]}, {"best", best.x[i]}};
    if (i < s.params.size()) {
      p["low"] = s.params[i].low;
      p["high"] = s.params[i].high;
      p["scale"] = s.params[i].log ? "log" : "linear";
    }
    params.push_back(p);
  }
  summary["parameters"] = params;
  json nz = json::array();
  for (std::size_t i = 0; i < s.terms.size(); ++i)
    nz.push_back({{"metric", metric_name(s.terms[i].metric)}, {"weight", s.terms[i].weight},
                  {"normaliser", norms[i].value}, {"source", norms[i].source}});
  summary["normalisers"] = nz;
  summary["train"] = {{"draws", s.train.size()},
                      {"objective", {{"start", sc_train_start.objective}, {"best", sc_train_best.objective}}},
                      {"metrics", {{"start", metric_means(m_train_start)}, {"best", metric_means(m_train_best)}}}};
  if (!s.test.empty()) {
    const auto m_test_start = run_draws(s, s.test, start, opt.threads);
    const auto m_test_best = run_draws(s, s.test, best.x, opt.threads);
    const Score a = score_metrics(s, norm, m_test_start, tf_test), b = score_metrics(s, norm, m_test_best, tf_test);
    res.test_start = a.objective;
    res.test_best = b.objective;
    summary["test"] = {{"draws", s.test.size()},
                       {"objective", {{"start", a.objective}, {"best", b.objective}}},
                       {"metrics", {{"start", metric_means(m_test_start)}, {"best", metric_means(m_test_best)}}}};
    summary["gap_test_minus_train"] = {{"start", a.objective - sc_train_start.objective},
                                       {"best", b.objective - sc_train_best.objective}};
  }

  // best.json: the base scenario with the best gains, fully resolved.
  const json best_scenario = build_scenario(candidate_scenario(s, s.base, best.x)).resolved();
  write_file_atomic(opt.out + "/best.json", best_scenario.dump(2) + "\n");
  std::string hist = header + "\n";
  for (const auto& r : rows) hist += row_line(r) + "\n";
  write_file_atomic(opt.out + "/history.csv", hist);

  // Tracks of the start and best gains on the first training scenario, and the figures.
  std::vector<std::string> figures;
  if (opt.figures) {
    RunOptions ro;
    ro.write_trajectory = true;
    run_to_dir(candidate_scenario(s, s.train[0].scenario, start), opt.out + "/tracks/start", ro);
    run_to_dir(candidate_scenario(s, s.train[0].scenario, best.x), opt.out + "/tracks/best", ro);
    fs::create_directories(opt.out + "/figures");
    const std::string script = std::string(USVBENCH_SOURCE_DIR) + "/analysis/plot_tune.py";
    const int rc = spawn_python(script, opt.out);
    if (rc != 0) {
      std::fprintf(stderr, "tune: warning: %s %s failed (exit %d); no figures (python3-matplotlib installed?)\n",
                   USVBENCH_PYTHON, script.c_str(), rc);
    } else {
      for (const char* f : {"convergence.png", "tracking.png"})
        if (fs::exists(opt.out + "/figures/" + f)) figures.push_back(f);
    }
  }
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  summary["wall_seconds"] = res.wall_seconds;
  summary["replayed_from_journal"] = replayed;
  write_file_atomic(opt.out + "/summary.json", summary.dump(2) + "\n");

  // Report.
  Report rep("usvbench tune");
  rep.paragraph(std::string(res.complete ? "Complete" : "Stopped early (finish with `--resume`)") + ": " +
                std::to_string(res.evaluations) + " evaluations (budget " + std::to_string(o.budget) +
                " + the start), " + std::to_string(replayed) + " replayed from the journal, " + fmt(res.wall_seconds) +
                " s wall. Algorithm `" + o.algorithm + "`" + (o.polish.empty() ? "" : ", polish `" + o.polish + "`") +
                ", seed " + std::to_string(o.seed) + ". Best at evaluation " + std::to_string(best_index) + ".");
  std::vector<std::vector<std::string>> prow;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    std::string bounds = "choice";
    if (i < s.params.size())
      bounds = "[" + fmt(s.params[i].low) + ", " + fmt(s.params[i].high) + "] " + (s.params[i].log ? "log" : "linear");
    prow.push_back({"`" + keys[i] + "`", bounds, format_number(start[i]), format_number(best.x[i])});
  }
  rep.heading("Parameters");
  rep.table({"key", "bounds", "start", "best"}, prow);
  rep.heading("Objective");
  std::string terms;
  for (std::size_t i = 0; i < s.terms.size(); ++i)
    terms += std::string(i ? " + " : "") + fmt(s.terms[i].weight) + " " + metric_name(s.terms[i].metric) + " / " +
             fmt(norms[i].value) + " (" + norms[i].source + ")";
  for (const auto& c : s.constraints)
    terms += std::string(" + ") + fmt(c.weight) + " max(0, (" + metric_name(c.metric) + " - " + fmt(c.max) + ")/" +
             fmt(std::fabs(c.max)) + ")^2";
  rep.paragraph("Per draw: " + terms + "; a diverged draw scores " + fmt(s.divergence_penalty) +
                " (1 + unfinished fraction of the horizon); a censored metric scores weight x " +
                fmt(s.censored_score) + ". The objective is the mean over the draws.");
  std::vector<std::vector<std::string>> orow = {
      {"train (" + std::to_string(s.train.size()) + " draws)", fmt(res.train_start), fmt(res.train_best)}};
  if (res.test_start)
    orow.push_back({"test (" + std::to_string(s.test.size()) + " draws)", fmt(*res.test_start), fmt(*res.test_best)});
  rep.table({"set", "objective at start", "objective at best"}, orow);
  rep.heading("Metrics (mean over non-diverged training draws)");
  std::vector<std::vector<std::string>> mrow;
  for (const auto& def : metric_schema()) {
    if (!def.in_summary) continue;
    const json& a = summary["train"]["metrics"]["start"][def.name];
    const json& b = summary["train"]["metrics"]["best"][def.name];
    mrow.push_back({def.name, def.unit, a.is_null() ? fmt(std::nan("")) : fmt(a.get<double>()),
                    b.is_null() ? fmt(std::nan("")) : fmt(b.get<double>())});
  }
  rep.table({"metric", "unit", "start", "best"}, mrow);
  if (!figures.empty()) {
    rep.heading("Figures");
    rep.image("figures/convergence.png", "best objective so far vs evaluation");
    rep.image("figures/tracking.png", "x-y path on " + s.train[0].label + ": start vs best gains");
  }
  rep.paragraph("Best gains: " + join_values(keys, best.x) + ". `best.json` runs as it is with `usvbench simulate`.");
  write_file_atomic(opt.out + "/report.md", rep.markdown());
  write_file_atomic(opt.out + "/report.html", rep.html());
  return res;
}

}  // namespace usv
