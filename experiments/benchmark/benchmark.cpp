// `usvbench benchmark`: the stages in order (benchmark.hpp). Resume: design.json
// carries the fingerprint of the resolved suite and profile and the
// normalisers; each tune replays its journal; each block of draw rows
// (DIR/rows/<controller>/seed<k>.csv, headed by the fingerprint and the
// gains' bits) is reused when it matches. Without --resume the stage files of
// an earlier benchmark in DIR are removed first.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "analysis/benchmark_design.hpp"
#include "experiments/benchmark/analysis.hpp"
#include "core/interrupt.hpp"
#include "core/json_file.hpp"
#include "experiments/benchmark/outputs.hpp"
#include "experiments/exec/task_distributor.hpp"
#include "experiments/exec/task_pool.hpp"
#include "experiments/io/output_dir.hpp"
#include "experiments/io/progress.hpp"
#include "experiments/tune/internal.hpp"

namespace usv {

namespace fs = std::filesystem;
using namespace benchmark_detail;

double check_design(const Suite& s, bool force) {
  const long fam = family_size(s);
  const int n = static_cast<int>(std::min<long>(s.profile.heldout, 1000000));
  const double p = stats::smallest_attainable_holm_p(n, static_cast<int>(fam));
  if (p < s.alpha || force) return p;
  int need = n;
  while (need < 100000 && stats::smallest_attainable_holm_p(need, static_cast<int>(fam)) >= s.alpha) ++need;
  throw InputError("profiles." + s.profile_name + ".heldout (or --heldout): " + std::to_string(n) +
                   " held-out draws per task cannot conclude: the primary family of " + std::to_string(fam) +
                   " comparisons (baselines x (tasks + overall)) reaches a smallest Holm-adjusted p of " +
                   format_number(p) + ", not below statistics.alpha " + format_number(s.alpha) +
                   "; raise heldout to at least " + std::to_string(need) +
                   ", raise statistics.alpha, or use fewer tasks or controllers (--force runs anyway)");
}

namespace {

const char* const kStageFiles[] = {"design.json", "tuning", "rows", "per_draw.csv", "tuning.json", "tuned", "tracks",
                                   "leaderboard.csv", "leaderboard.json", "verdicts.json", "report.md", "report.html",
                                   "figures"};

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The rows of one (controller, tuning seed) on every draw, from DIR/rows/ when it matches `head`.
bool reuse_rows(const std::string& path, const std::string& head, std::size_t count, std::vector<std::string>& rows) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return false;
  std::stringstream in(read_text(path));
  std::string line;
  if (!std::getline(in, line) || line != head) return false;
  std::vector<std::string> got;
  while (std::getline(in, line)) got.push_back(line);
  if (got.size() != count) return false;
  rows = std::move(got);
  return true;
}

}  // namespace

BenchmarkResult run_benchmark(const Suite& s, const BenchmarkOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  BenchmarkResult res;
  res.smallest_p = check_design(s, opt.force);
  res.forced = res.smallest_p >= s.alpha;
  resolve_threads(opt.threads);
  TaskDistributor& dist = task_distributor(opt.threads);
  const bool writer = dist.is_writer();
  const std::size_t nc = s.controllers.size(), nt = s.tasks.size();
  const long K = s.profile.tuning_seeds;
  const std::string fp = fnv_hex(s.source.dump());
  const std::string design_path = opt.out + "/design.json";

  // (1) The normalisers: the proposed controller at each task's own default gains.
  Norms norms(nt);
  std::vector<std::vector<std::string>> nsrc(nt);
  bool have_norms = false;
  if (opt.resume && fs::exists(design_path)) {
    const json d = load_json_file(design_path);
    if (!d.contains("fingerprint") || d["fingerprint"] != fp)
      throw InputError("--resume: " + design_path +
                       " belongs to another suite, profile, seed or plug-in file (--plugin); run without --resume");
    for (std::size_t t = 0; t < nt; ++t)
      for (const auto& term : s.controllers[0].tune[t].terms) {
        const json& e = d["normalisation"][s.tasks[t].name][metric_name(term.metric)];
        norms[t].push_back(e["value"].get<double>());
        nsrc[t].push_back(e["source"].get<std::string>());
      }
    have_norms = true;
  }
  dist.barrier();
  if (writer && !opt.resume)
    for (const char* f : kStageFiles) fs::remove_all(fs::path(opt.out) / f);
  if (writer) fs::create_directories(opt.out);
  const std::vector<DrawRef> trefs = train_refs(s);
  if (!have_norms) {
    const auto m = run_refs(s, 0, nullptr, trefs, opt.threads);
    res.runs += static_cast<long>(m.size());
    for (std::size_t t = 0; t < nt; ++t) {
      std::vector<RunMetrics> mt;
      for (std::size_t i = 0; i < trefs.size(); ++i)
        if (trefs[i].task == t) mt.push_back(m[i]);
      for (const auto& z : tune_detail::normalisers_from(s.controllers[0].tune[t], mt)) {
        norms[t].push_back(z.value);
        nsrc[t].push_back(z.source);
      }
    }
    if (writer) write_file_atomic(design_path, design_json(s, norms, nsrc, res.smallest_p, res.forced, fp).dump(2) + "\n");
  }
  throw_if_interrupted();

  // (2) Every controller from every tuning seed: same objective, draws and budget.
  std::vector<std::vector<SeedTune>> tunes(nc);
  {
    ProgressBar bar("benchmark tune", opt.progress && writer);
    double done = 0;
    const double total = static_cast<double>(nc) * static_cast<double>(K) * static_cast<double>(s.profile.budget + 1) *
                         static_cast<double>(trefs.size());  // draws (simulations)
    for (std::size_t c = 0; c < nc; ++c)
      for (long k = 0; k < K; ++k) {
        tunes[c].push_back(tune_seed(s, norms, c, k, opt, bar, done, total));
        res.runs += tunes[c].back().simulated;
        res.replayed += tunes[c].back().replayed;
        if (writer) write_file_atomic(opt.out + "/" + history_name(s, c, k), history_csv(s, c, tunes[c].back()));
      }
    bar.finish();
  }

  // (3) The gains of every tuning seed on every draw (training and held-out), common to every controller.
  const std::vector<DrawRef> refs = all_refs(s);
  std::vector<std::vector<std::vector<std::string>>> rows(nc, std::vector<std::vector<std::string>>(static_cast<std::size_t>(K)));
  {
    ProgressBar bar("benchmark draws", opt.progress && writer);
    const double total = static_cast<double>(nc * static_cast<std::size_t>(K) * refs.size());
    double done = 0;
    for (std::size_t c = 0; c < nc; ++c)
      for (long k = 0; k < K; ++k) {
        const SeedTune& st = tunes[c][static_cast<std::size_t>(k)];
        const std::vector<double>& x = st.rows[st.best].x;
        std::string gh;
        for (double v : x) gh += " " + hex_bits(v);
        const std::string head = "# usvbench benchmark rows " + fp + gh;
        const std::string path = opt.out + "/rows/" + s.controllers[c].name + "/seed" + std::to_string(k) + ".csv";
        auto& out = rows[c][static_cast<std::size_t>(k)];
        const bool reused = opt.resume && reuse_rows(path, head, refs.size(), out);
        dist.barrier();  // every rank decided before the writer writes the block
        if (reused) {
          ++res.replayed;
        } else {
          const double before = done;
          const std::string note = s.controllers[c].name + " seed " + std::to_string(k);
          out = draw_rows(s, norms, c, st.seed, refs, run_refs(s, c, &x, refs, opt.threads, [&] {
                            done += 1;
                            bar.update(done, total, note);
                          }));
          done = before;
          res.runs += static_cast<long>(refs.size());
          if (writer) {
            fs::create_directories(fs::path(path).parent_path());
            std::string text = head + "\n";
            for (const auto& l : out) text += l + "\n";
            write_file_atomic(path, text);
          }
        }
        done += static_cast<double>(refs.size());
        bar.update(done, total, s.controllers[c].name + " seed " + std::to_string(k));
      }
    bar.finish();
  }
  throw_if_interrupted();

  // (4) The files of analysis.hpp, the tuned scenarios and the tracks.
  if (writer) {
    std::string text = per_draw_header() + "\n";
    for (std::size_t i = 0; i < refs.size(); ++i)
      for (std::size_t c = 0; c < nc; ++c)
        for (long k = 0; k < K; ++k) text += rows[c][static_cast<std::size_t>(k)][i] + "\n";
    json tj = json::object();
    for (std::size_t c = 0; c < nc; ++c) {
      std::size_t chosen = 0;
      json seeds = json::array();
      for (std::size_t k = 0; k < tunes[c].size(); ++k) {
        const SeedTune& st = tunes[c][k];
        if (st.rows[st.best].objective.value < tunes[c][chosen].rows[tunes[c][chosen].best].objective.value) chosen = k;
        json e = seed_json(s, c, st);
        e["history"] = history_name(s, c, static_cast<long>(k));
        seeds.push_back(e);
      }
      tj[s.controllers[c].name] = {{"seeds", seeds}, {"chosen_seed", tunes[c][chosen].seed}};
      write_tuned(s, opt, c, tunes[c], chosen);
      const std::vector<double>& x = tunes[c][chosen].rows[tunes[c][chosen].best].x;
      for (std::size_t t = 0; t < nt; ++t) write_track(s, opt, c, t, x);
    }
    write_file_atomic(opt.out + "/tuning.json", json({{"controllers", tj}}).dump(2) + "\n");
    write_file_atomic(opt.out + "/per_draw.csv", text);
  }
  // (5) The statistics stage, from the files alone.
  if (writer && opt.analysis) {
    BenchmarkAnalysisOptions ao;
    ao.figures = opt.figures;
    write_benchmark_analysis(opt.out, ao);
  }
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace usv
