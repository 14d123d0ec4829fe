#include "experiments/montecarlo.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include <omp.h>

#include "analysis/report.hpp"
#include "analysis/statistics.hpp"
#include "core/random.hpp"
#include "experiments/output_dir.hpp"
#include "experiments/progress.hpp"
#include "experiments/run.hpp"

namespace usv {

namespace fs = std::filesystem;

namespace {

// Columns of runs.csv after run, config, seed, the drawn variables, status and
// diverged_time: every deterministic metric of the schema (wall time would make
// the file depend on the machine and the thread count).
std::vector<Metric> journal_metrics() {
  std::vector<Metric> m;
  for (const auto& d : metric_schema())
    if (d.deterministic) m.push_back(d.id);
  return m;
}
const std::vector<Metric>& kJournalMetrics() {
  static const std::vector<Metric> m = journal_metrics();
  return m;
}

// Metrics summarised per configuration and compared in pairs.
std::vector<Metric> summary_metric_list() {
  std::vector<Metric> m;
  for (const auto& d : metric_schema())
    if (d.in_summary) m.push_back(d.id);
  return m;
}
const std::vector<Metric>& kSummary() {
  static const std::vector<Metric> m = summary_metric_list();
  return m;
}

constexpr const char* kJournal = "runs.journal.csv";

std::string header(const Sweep& s) {
  std::string h = "run,config,seed";
  for (const auto& v : s.variables) h += "," + v.key;
  h += ",status,diverged_time";
  for (Metric m : kJournalMetrics()) h += std::string(",") + metric_name(m);
  return h;
}

std::string field(double v) { return std::isfinite(v) ? format_number(v) : ""; }

std::string format_row(long run, const std::string& config, const RunDraw& d, const std::string& status,
                       const RunMetrics* metrics) {
  std::string r = std::to_string(run) + "," + config + "," + std::to_string(d.seed);
  for (const auto& v : d.values) r += "," + v;
  r += "," + status + "," + (metrics ? field(metrics->diverged_time) : "");
  for (Metric m : kJournalMetrics()) r += "," + (metrics ? field((*metrics)[m]) : "");
  return r;
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

constexpr std::size_t kNumSummary = kSummaryMetricCount;

// One journal row, kept compact: the line itself plus what the statistics need.
struct Row {
  long run = 0;
  std::size_t config = 0;
  std::string line;
  std::string status;
  double metric[kNumSummary];  // kSummary(), NaN where empty
};

double to_double(const std::string& f) { return f.empty() ? std::nan("") : std::stod(f); }

// Reads the complete rows of a journal; a torn last line (killed mid-write) is dropped.
std::vector<Row> read_journal(const std::string& path, const Sweep& s, const std::string& expected_header) {
  std::vector<Row> rows;
  std::ifstream in(path, std::ios::binary);
  if (!in) return rows;
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  std::size_t pos = 0;
  bool first = true;
  const auto cols = split_csv(expected_header);
  const std::size_t ncol = cols.size();
  std::size_t status_col = 0, metric_col[kNumSummary] = {};
  for (std::size_t i = 0; i < ncol; ++i) {
    if (cols[i] == "status") status_col = i;
    for (std::size_t k = 0; k < kNumSummary; ++k)
      if (cols[i] == metric_name(kSummary()[k])) metric_col[k] = i;
  }
  std::map<std::string, std::size_t> config_index;
  for (std::size_t i = 0; i < s.configs.size(); ++i) config_index[s.configs[i].name] = i;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) break;  // torn line
    const std::string line = text.substr(pos, nl - pos);
    pos = nl + 1;
    if (first) {
      first = false;
      if (line != expected_header) throw InputError(path + ": header does not match this sweep");
      continue;
    }
    Row r;
    const auto fields = split_csv(line);
    if (fields.size() != ncol) continue;
    auto ci = config_index.find(fields[1]);
    if (ci == config_index.end()) continue;
    r.run = std::stol(fields[0]);
    r.config = ci->second;
    r.line = line;
    r.status = fields[status_col];
    for (std::size_t k = 0; k < kNumSummary; ++k) r.metric[k] = to_double(fields[metric_col[k]]);
    rows.push_back(std::move(r));
  }
  return rows;
}

void sort_unique(std::vector<Row>& rows) {
  std::sort(rows.begin(), rows.end(),
            [](const Row& a, const Row& b) { return a.run != b.run ? a.run < b.run : a.config < b.config; });
  rows.erase(std::unique(rows.begin(), rows.end(),
                         [](const Row& a, const Row& b) { return a.run == b.run && a.config == b.config; }),
             rows.end());
}

// Bootstrap streams: deterministic per (master seed, configuration, metric).
std::uint64_t rng_seed_for(std::uint64_t master, std::size_t a, std::size_t b) {
  return rng::derive_seed(master, "montecarlo-bootstrap", a * 1000 + b);
}

json stat_block(const std::vector<double>& v, std::uint64_t seed) {
  json j;
  j["n"] = v.size();
  if (v.empty()) return j;
  const auto ci = stats::bootstrap_mean_ci(v, 2000, 0.95, seed);
  const auto ps = stats::percentiles(v, {5, 50, 95});
  auto num = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
  j["mean"] = num(stats::mean(v));
  j["std"] = num(v.size() > 1 ? stats::sample_std(v) : std::nan(""));
  j["median"] = num(ps[1]);
  j["p5"] = num(ps[0]);
  j["p95"] = num(ps[2]);
  j["mean_ci95"] = {num(ci.lower), num(ci.upper)};
  return j;
}

struct Finalized {
  json summary;
  json paired;
  long diverged = 0;
};

// Summary statistics per configuration and metric, and paired comparisons of
// every configuration against the first (common random numbers).
Finalized summarise(const Sweep& s, const std::vector<Row>& rows) {
  Finalized f;
  f.summary = json::object();
  // values[c][k][i]: metric k of the i-th run present, NaN when diverged, invalid, null or absent.
  std::vector<long> run_ids;
  for (const auto& r : rows)
    if (run_ids.empty() || run_ids.back() != r.run) run_ids.push_back(r.run);  // rows are sorted
  const std::size_t nc = s.configs.size(), nr = run_ids.size();
  std::vector<std::vector<std::vector<double>>> values(
      nc, std::vector<std::vector<double>>(kNumSummary, std::vector<double>(nr, std::nan(""))));
  std::vector<long> diverged(nc, 0), invalid(nc, 0), total(nc, 0);
  for (const auto& r : rows) {
    const std::size_t i = std::lower_bound(run_ids.begin(), run_ids.end(), r.run) - run_ids.begin();
    ++total[r.config];
    if (r.status == "diverged") ++diverged[r.config];
    if (r.status == "invalid") ++invalid[r.config];
    if (r.status == "ok")
      for (std::size_t k = 0; k < kNumSummary; ++k) values[r.config][k][i] = r.metric[k];
  }
  for (std::size_t c = 0; c < s.configs.size(); ++c) {
    json cj;
    cj["runs"] = total[c];
    cj["diverged"] = diverged[c];
    cj["invalid"] = invalid[c];
    f.diverged += diverged[c];
    json mj;
    for (std::size_t k = 0; k < kNumSummary; ++k) {
      const char* m = metric_name(kSummary()[k]);
      std::vector<double> v;
      long missing = 0;
      for (double x : values[c][k]) {
        if (std::isfinite(x)) v.push_back(x);
        else ++missing;
      }
      missing -= static_cast<long>(nr) - total[c];  // runs absent for this configuration
      json b = stat_block(v, rng_seed_for(s.seed, c, k));
      b["missing"] = missing;  // diverged, invalid or never reached (settling times)
      mj[m] = b;
    }
    cj["metrics"] = mj;
    f.summary[s.configs[c].name] = cj;
  }
  f.paired = json::object();
  for (std::size_t c = 1; c < s.configs.size(); ++c) {
    json pj;
    for (std::size_t k = 0; k < kNumSummary; ++k) {
      const char* m = metric_name(kSummary()[k]);
      std::vector<double> a, b;  // a: this configuration, b: the reference (first)
      for (std::size_t i = 0; i < nr; ++i) {
        const double x = values[c][k][i], y = values[0][k][i];
        if (std::isfinite(x) && std::isfinite(y)) {
          a.push_back(x);
          b.push_back(y);
        }
      }
      json e;
      e["pairs"] = a.size();
      if (!a.empty()) {
        const auto d = stats::paired_differences(a, b);
        const auto ci = stats::bootstrap_mean_ci(d, 2000, 0.95, rng_seed_for(s.seed, 1000 + c, k));
        const auto w = stats::wilcoxon_signed_rank(d);
        auto num = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
        e["mean_difference"] = num(stats::mean(d));
        e["difference_ci95"] = {num(ci.lower), num(ci.upper)};
        e["wilcoxon_p"] = num(w.p_value);
        e["wilcoxon_exact"] = w.exact;
        e["win_rate"] = num(stats::win_rate(a, b));  // fraction of runs where this config is lower (better)
      }
      pj[m] = e;
    }
    f.paired[s.configs[c].name] = pj;
  }
  return f;
}

std::string summary_csv(const Sweep& s, const Finalized& f) {
  std::string o = "config,metric,n,missing,mean,std,median,p5,p95,mean_ci95_low,mean_ci95_high,runs,diverged\n";
  auto g = [](const json& j, const char* k) { return j.contains(k) && !j[k].is_null() ? format_number(j[k].get<double>()) : std::string(); };
  for (const auto& c : s.configs) {
    const json& cj = f.summary[c.name];
    for (Metric id : kSummary()) {
      const char* m = metric_name(id);
      const json& b = cj["metrics"][m];
      o += c.name + "," + m + "," + std::to_string(b["n"].get<long>()) + "," + std::to_string(b["missing"].get<long>()) +
           "," + g(b, "mean") + "," + g(b, "std") + "," + g(b, "median") + "," + g(b, "p5") + "," + g(b, "p95") + "," +
           (b.contains("mean_ci95") && !b["mean_ci95"][0].is_null() ? format_number(b["mean_ci95"][0].get<double>()) : "") + "," +
           (b.contains("mean_ci95") && !b["mean_ci95"][1].is_null() ? format_number(b["mean_ci95"][1].get<double>()) : "") + "," +
           std::to_string(cj["runs"].get<long>()) + "," + std::to_string(cj["diverged"].get<long>()) + "\n";
    }
  }
  return o;
}

std::string paired_csv(const Sweep& s, const Finalized& f) {
  std::string o = "config,reference,metric,pairs,mean_difference,ci95_low,ci95_high,wilcoxon_p,win_rate\n";
  auto g = [](const json& j) { return j.is_null() ? std::string() : format_number(j.get<double>()); };
  for (std::size_t c = 1; c < s.configs.size(); ++c) {
    const json& pj = f.paired[s.configs[c].name];
    for (Metric id : kSummary()) {
      const char* m = metric_name(id);
      const json& e = pj[m];
      o += s.configs[c].name + "," + s.configs[0].name + "," + m + "," + std::to_string(e["pairs"].get<long>());
      if (e["pairs"].get<long>() > 0)
        o += "," + g(e["mean_difference"]) + "," + g(e["difference_ci95"][0]) + "," + g(e["difference_ci95"][1]) + "," +
             g(e["wilcoxon_p"]) + "," + g(e["win_rate"]);
      else
        o += ",,,,,";
      o += "\n";
    }
  }
  return o;
}

std::string cell(const json& b, const char* k) {
  return b.contains(k) && !b[k].is_null() ? fmt(b[k].get<double>()) : "—";
}

void write_report(const std::string& dir, const Sweep& s, const Finalized& f, const std::vector<std::string>& figures) {
  Report r("usvbench Monte Carlo sweep");
  r.paragraph(std::to_string(s.runs) + " runs x " + std::to_string(s.configs.size()) + " configurations, master seed " +
              std::to_string(s.seed) + ". Run i draws the same sea state, model error and initial state for every "
              "configuration (common random numbers), so comparisons are paired. The plant uses the perturbed vessel "
              "(model_error), the controller and observer keep the nominal one. Statistics over runs that did not "
              "diverge; `missing` counts diverged runs and, for settling times, runs that never settled.");
  r.heading("Per configuration");
  std::vector<std::vector<std::string>> rows;
  for (const auto& c : s.configs) {
    const json& cj = f.summary[c.name];
    rows.push_back({c.name, std::to_string(cj["runs"].get<long>()), std::to_string(cj["diverged"].get<long>())});
  }
  r.table({"configuration", "runs", "diverged"}, rows);
  for (Metric id : {Metric::iae, Metric::rms_ep_steady, Metric::final_ep, Metric::settling_time, Metric::peak_tau_u,
                    Metric::peak_tau_r, Metric::chattering_tau_r, Metric::dist_rms_error_r}) {
    const char* m = metric_name(id);
    rows.clear();
    for (const auto& c : s.configs) {
      const json& b = f.summary[c.name]["metrics"][m];
      std::string ci = b.contains("mean_ci95") && !b["mean_ci95"][0].is_null()
                           ? "[" + fmt(b["mean_ci95"][0].get<double>()) + ", " + fmt(b["mean_ci95"][1].get<double>()) + "]"
                           : "—";
      rows.push_back({c.name, std::to_string(b["n"].get<long>()), std::to_string(b["missing"].get<long>()),
                      cell(b, "mean"), cell(b, "std"), cell(b, "median"), cell(b, "p5"), cell(b, "p95"), ci});
    }
    r.heading(std::string("Metric ") + m, 3);
    r.table({"configuration", "n", "missing", "mean", "std", "median", "p5", "p95", "95 % CI of mean (bootstrap)"}, rows);
  }
  if (s.configs.size() > 1) {
    r.heading("Paired comparison against " + s.configs[0].name);
    r.paragraph("difference = configuration - " + s.configs[0].name + " per run; win rate = fraction of runs where the "
                "configuration is lower (better), ties count half; two-sided Wilcoxon signed-rank p-value.");
    rows.clear();
    for (std::size_t c = 1; c < s.configs.size(); ++c)
      for (Metric id : {Metric::iae, Metric::rms_ep_steady, Metric::final_ep, Metric::settling_time, Metric::peak_tau_r,
                        Metric::chattering_tau_r}) {
        const char* m = metric_name(id);
        const json& e = f.paired[s.configs[c].name][m];
        if (e["pairs"].get<long>() == 0) {
          rows.push_back({s.configs[c].name, m, "0", "—", "—", "—", "—"});
          continue;
        }
        rows.push_back({s.configs[c].name, m, std::to_string(e["pairs"].get<long>()),
                        e["mean_difference"].is_null() ? "—" : fmt(e["mean_difference"].get<double>()),
                        "[" + (e["difference_ci95"][0].is_null() ? std::string("—") : fmt(e["difference_ci95"][0].get<double>())) +
                            ", " + (e["difference_ci95"][1].is_null() ? std::string("—") : fmt(e["difference_ci95"][1].get<double>())) + "]",
                        e["wilcoxon_p"].is_null() ? "—" : fmt(e["wilcoxon_p"].get<double>(), 3),
                        e["win_rate"].is_null() ? "—" : fmt(e["win_rate"].get<double>(), 3)});
      }
    r.table({"configuration", "metric", "pairs", "mean difference", "95 % CI", "Wilcoxon p", "win rate"}, rows);
  }
  if (!figures.empty()) {
    r.heading("Figures");
    for (const auto& fig : figures) r.image("figures/" + fig, fig);
  }
  write_file_atomic(dir + "/report.md", r.markdown());
  write_file_atomic(dir + "/report.html", r.html());
}

// Writes runs.csv (sorted), summary, paired comparisons, figures and report.
long finalize(const std::string& dir, const Sweep& s, std::vector<Row> rows, bool figures) {
  sort_unique(rows);
  const std::string hdr = header(s);
  std::string csv = hdr + "\n";
  for (const auto& r : rows) csv += r.line + "\n";
  write_file_atomic(dir + "/runs.csv", csv);
  const Finalized f = summarise(s, rows);
  write_file_atomic(dir + "/summary.json", f.summary.dump(2) + "\n");
  write_file_atomic(dir + "/summary.csv", summary_csv(s, f));
  write_file_atomic(dir + "/paired.json", f.paired.dump(2) + "\n");
  write_file_atomic(dir + "/paired.csv", paired_csv(s, f));
  std::vector<std::string> figs;
  if (figures) {
    const std::string script = std::string(USVBENCH_SOURCE_DIR) + "/analysis/plot_montecarlo.py";
    const std::string cmd = std::string(USVBENCH_PYTHON) + " \"" + script + "\" \"" + dir + "\"";
    if (std::system(cmd.c_str()) != 0) throw std::runtime_error("figures: `" + cmd + "` failed");
    for (const auto& e : fs::directory_iterator(dir + "/figures"))
      if (e.path().extension() == ".png") figs.push_back(e.path().filename().string());
    std::sort(figs.begin(), figs.end());
  }
  write_report(dir, s, f, figs);
  return f.diverged;
}

json shard_json(long k, long n) { return {{"k", k}, {"n", n}}; }

}  // namespace

MonteCarloResult montecarlo(const MonteCarloOptions& opt) {
  const auto start = std::chrono::steady_clock::now();
  json src = load_json_file(opt.sweep_path);
  if (opt.runs) src["runs"] = *opt.runs;
  if (opt.seed) src["seed"] = *opt.seed;
  if (opt.keep) src["keep"] = *opt.keep;
  const Sweep s = sweep_from_json(src, fs::path(opt.sweep_path).parent_path().string());
  if (opt.shard_n < 1 || opt.shard_k < 1 || opt.shard_k > opt.shard_n)
    throw InputError("--shard: expected k/n with 1 <= k <= n");

  const std::string journal = opt.out + "/" + kJournal;
  const std::string hdr = header(s);
  std::vector<Row> rows;
  if (fs::exists(journal)) {
    if (!opt.resume)
      throw InputError(opt.out + ": already holds a sweep (" + kJournal +
                       "); pass --resume to continue it or choose another --out");
    const json stored = load_json_file(opt.out + "/sweep.json");
    if (stored != s.source) throw InputError(opt.out + "/sweep.json: a different sweep is stored there; cannot resume");
    const json shard = load_json_file(opt.out + "/shard.json");
    if (shard != shard_json(opt.shard_k, opt.shard_n))
      throw InputError(opt.out + "/shard.json: stored shard " + shard.dump() + " differs from --shard");
    rows = read_journal(journal, s, hdr);
  }
  fs::create_directories(opt.out);
  write_file_atomic(opt.out + "/sweep.json", s.source.dump(2) + "\n");
  write_file_atomic(opt.out + "/shard.json", shard_json(opt.shard_k, opt.shard_n).dump() + "\n");
  {  // the journal holds exactly the complete rows (a torn last line is dropped)
    std::string text = hdr + "\n";
    for (const auto& r : rows) text += r.line + "\n";
    write_file_atomic(journal, text);
  }

  std::set<std::pair<long, std::size_t>> done;
  for (const auto& r : rows) done.insert({r.run, r.config});
  std::vector<std::pair<long, std::size_t>> todo;
  long total = 0;
  for (long i = opt.shard_k - 1; i < s.runs; i += opt.shard_n)
    for (std::size_t c = 0; c < s.configs.size(); ++c) {
      ++total;
      if (!done.count({i, c})) todo.push_back({i, c});
    }
  const long limit = opt.max_tasks >= 0 ? std::min<long>(opt.max_tasks, static_cast<long>(todo.size()))
                                        : static_cast<long>(todo.size());

  std::FILE* jf = std::fopen(journal.c_str(), "ab");
  if (!jf) throw std::runtime_error("cannot append to " + journal);
  std::atomic<long> finished{0};
  std::vector<std::string> errors;
  ProgressBar bar("montecarlo", opt.progress);
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
#pragma omp parallel for schedule(dynamic, 1)
  for (long t = 0; t < limit; ++t) {
    const auto [run, c] = todo[t];
    std::string row;
    try {
      const RunDraw d = draw_run(s, run);
      const json spec = configured_scenario(s, d, c);
      std::string status = "ok";
      std::optional<RunMetrics> metrics;
      try {
        if (run < s.keep) {
          RunOptions ro;
          metrics = run_to_dir(spec, opt.out + "/trajectories/run_" + std::to_string(run) + "/" + s.configs[c].name, ro)
                        .metrics;
        } else {
          metrics = run_in_memory(build_scenario(spec)).metrics;
        }
        if (metrics->diverged) status = "diverged";
      } catch (const InputError&) {
        status = "invalid";  // a draw gave a non-physical scenario: a row, never a crash
      }
      row = format_row(run, s.configs[c].name, d, status, metrics ? &*metrics : nullptr) + "\n";
    } catch (const std::exception& e) {
#pragma omp critical(mc_errors)
      errors.push_back(e.what());
      continue;
    }
#pragma omp critical(mc_journal)
    {
      std::fwrite(row.data(), 1, row.size(), jf);
      std::fflush(jf);
      const long n = ++finished;
      bar.update(static_cast<double>(n), static_cast<double>(limit));
    }
  }
  bar.finish();
  std::fclose(jf);
  if (!errors.empty()) throw std::runtime_error("montecarlo: " + errors.front());

  MonteCarloResult res;
  res.tasks_total = total;
  res.tasks_run = finished;
  rows = read_journal(journal, s, hdr);
  sort_unique(rows);
  res.tasks_done = static_cast<long>(rows.size());
  if (res.tasks_done == total) {
    res.diverged = finalize(opt.out, s, rows, opt.figures);
    res.finalized = true;
  }
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

MonteCarloResult merge_shards(const std::vector<std::string>& dirs, const std::string& out, bool figures) {
  if (dirs.empty()) throw InputError("merge: give at least one shard folder");
  const json src = load_json_file(dirs[0] + "/sweep.json");
  const Sweep s = sweep_from_json(src, dirs[0]);
  const std::string hdr = header(s);
  std::vector<Row> rows;
  for (const auto& d : dirs) {
    if (load_json_file(d + "/sweep.json") != src) throw InputError(d + ": holds a different sweep than " + dirs[0]);
    auto r = read_journal(d + "/" + kJournal, s, hdr);
    rows.insert(rows.end(), r.begin(), r.end());
  }
  sort_unique(rows);
  MonteCarloResult res;
  res.tasks_total = s.runs * static_cast<long>(s.configs.size());
  res.tasks_done = static_cast<long>(rows.size());
  if (res.tasks_done != res.tasks_total)
    throw InputError("merge: " + std::to_string(res.tasks_done) + " of " + std::to_string(res.tasks_total) +
                     " (run, configuration) rows present; a shard is missing or unfinished");
  fs::create_directories(out);
  write_file_atomic(out + "/sweep.json", src.dump(2) + "\n");
  write_file_atomic(out + "/shard.json", shard_json(1, 1).dump() + "\n");
  std::string text = hdr + "\n";
  for (const auto& r : rows) text += r.line + "\n";
  write_file_atomic(out + "/" + kJournal, text);
  res.diverged = finalize(out, s, rows, figures);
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
