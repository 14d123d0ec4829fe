// The files of the run stages (experiments/benchmark/analysis.hpp fixes their
// formats): design.json, the per-draw rows, tuning.json, the tuned scenarios
// and the tracks. Written by the writer process only, each file whole
// (write_file_atomic / OutputDir: temporary name, fsync, rename).
#include <cmath>
#include <filesystem>

#include "analysis/benchmark_design.hpp"
#include "experiments/benchmark/outputs.hpp"
#include "experiments/io/output_dir.hpp"
#include "experiments/run/run.hpp"
#include "experiments/sim/scenario.hpp"

namespace usv {
namespace benchmark_detail {

namespace fs = std::filesystem;

namespace {
std::string field(double v) { return std::isfinite(v) ? format_number(v) : ""; }
}  // namespace

json design_json(const Suite& s, const Norms& n, const std::vector<std::vector<std::string>>& src, double smallest_p,
                 bool forced, const std::string& fingerprint) {
  json d;
  d["proposed"] = s.proposed;
  d["controllers"] = json::array();
  for (const auto& c : s.controllers) d["controllers"].push_back(c.name);
  d["tasks"] = json::array();
  json norm = json::object();
  for (std::size_t t = 0; t < s.tasks.size(); ++t) {
    const SuiteTask& task = s.tasks[t];
    json tr = {{"draws", task.train.size()}, {"seeds", json::array()}};
    json ho = {{"draws", task.heldout.size()}, {"seeds", json::array()}};
    for (const auto& r : task.train) tr["seeds"].push_back(r.seed);
    for (const auto& r : task.heldout) ho["seeds"].push_back(r.seed);
    d["tasks"].push_back({{"name", task.name}, {"weight", task.weight},
                          {"horizon", json_at(task.scenario, "simulation.t_final")->get<double>()},
                          {"train", tr}, {"heldout", ho}});
    json terms = json::object();
    const TuneSpec& spec = s.controllers[0].tune[t];
    for (std::size_t i = 0; i < spec.terms.size(); ++i)
      terms[metric_name(spec.terms[i].metric)] = {{"value", n[t][i]}, {"source", src[t][i]}};
    norm[task.name] = terms;
  }
  d["tuning_seeds"] = json::array();
  for (long k = 0; k < s.profile.tuning_seeds; ++k) d["tuning_seeds"].push_back(s.seed + static_cast<std::uint64_t>(k));
  d["budget"] = s.profile.budget;
  d["alpha"] = s.alpha;
  json fam = json::array();
  for (std::size_t c = 1; c < s.controllers.size(); ++c) {
    for (const auto& t : s.tasks) fam.push_back({{"baseline", s.controllers[c].name}, {"task", t.name}});
    fam.push_back({{"baseline", s.controllers[c].name}, {"task", "overall"}});
  }
  d["family"] = {{"primary", fam}, {"size", fam.size()}};
  d["smallest_attainable_adjusted_p"] = smallest_p;
  d["forced"] = forced;
  d["normalisation"] = norm;
  d["profile"] = {{"name", s.profile_name}, {"budget", s.profile.budget}, {"tuning_seeds", s.profile.tuning_seeds},
                  {"train_draws", s.profile.train_draws}, {"heldout", s.profile.heldout},
                  {"horizon_scale", s.profile.horizon_scale}};
  d["seed"] = s.seed;
  d["fingerprint"] = fingerprint;
  d["suite"] = s.source;
  return d;
}

std::string per_draw_header() {
  std::string h = "task,split,draw,draw_seed,controller,tuning_seed,score";
  for (const auto& def : metric_schema())
    if (def.deterministic) h += std::string(",") + def.name;
  return h + ",status";
}

std::vector<std::string> draw_rows(const Suite& s, const Norms& n, std::size_t c, std::uint64_t tuning_seed,
                                   const std::vector<DrawRef>& refs, const std::vector<RunMetrics>& m) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < refs.size(); ++i) {
    const DrawRef& r = refs[i];
    std::string l = s.tasks[r.task].name + (r.heldout ? ",heldout," : ",train,") + std::to_string(r.index) + "," +
                    std::to_string(draw_of(s, r).seed) + "," + s.controllers[c].name + "," +
                    std::to_string(tuning_seed) + "," + format_number(draw_score(s, n, r.task, m[i]));
    for (const auto& def : metric_schema())
      if (def.deterministic) l += "," + field(m[i][def.id]);
    l += m[i].diverged ? ",diverged" : ",ok";
    out.push_back(std::move(l));
  }
  return out;
}

json seed_json(const Suite& s, std::size_t c, const SeedTune& st) {
  const auto keys = tuned_keys(s.controllers[c].tune[0]);
  const TuneRow& b = st.rows[st.best];
  json p = json::object();
  for (std::size_t i = 0; i < keys.size(); ++i) p[keys[i]] = b.x[i];
  json per = json::object();
  for (std::size_t t = 0; t < s.tasks.size(); ++t) per[s.tasks[t].name] = b.objective.per_task[t];
  return {{"seed", st.seed}, {"train_score", b.objective.value}, {"train_score_per_task", per},
          {"evaluations", st.rows.size()}, {"best_evaluation", st.best}, {"parameters", p}};
}

std::string history_csv(const Suite& s, std::size_t c, const SeedTune& st) {
  std::string h = "evaluation,phase";
  for (const auto& k : tuned_keys(s.controllers[c].tune[0])) h += "," + k;
  h += ",objective";
  for (const auto& t : s.tasks) h += ",task_" + t.name;
  h += ",best_so_far\n";
  double best = INFINITY;
  for (std::size_t i = 0; i < st.rows.size(); ++i) {
    const TuneRow& r = st.rows[i];
    best = std::min(best, r.objective.value);
    h += std::to_string(i) + "," + r.phase;
    for (double v : r.x) h += "," + format_number(v);
    h += "," + format_number(r.objective.value);
    for (double v : r.objective.per_task) h += "," + format_number(v);
    h += "," + format_number(best) + "\n";
  }
  return h;
}

void write_tuned(const Suite& s, const BenchmarkOptions& opt, std::size_t c, const std::vector<SeedTune>& seeds,
                 std::size_t chosen) {
  const std::string dir = opt.out + "/tuned/" + s.controllers[c].name;
  OutputDir od(dir);
  const std::vector<double>& x = seeds[chosen].rows[seeds[chosen].best].x;
  for (std::size_t t = 0; t < s.tasks.size(); ++t) {
    json sc = build_scenario(controller_scenario(s, c, t, s.tasks[t].scenario, &x)).resolved();
    sc["description"] = "usvbench benchmark: task " + s.tasks[t].name + " with the tuned gains of " +
                        s.controllers[c].name + " (tuning seed " + std::to_string(seeds[chosen].seed) + ")";
    od.write_json(s.tasks[t].name + ".json", sc);
  }
  for (std::size_t k = 0; k < seeds.size(); ++k) od.write_json("seed" + std::to_string(k) + ".json", seed_json(s, c, seeds[k]));
  od.commit();
}

void write_track(const Suite& s, const BenchmarkOptions& opt, std::size_t c, std::size_t t, const std::vector<double>& x) {
  json sc = controller_scenario(s, c, t, s.tasks[t].heldout.at(0).scenario, &x);
  const double dt = json_at(sc, "simulation.dt")->get<double>();
  const double tf = json_at(sc, "simulation.t_final")->get<double>();
  // About 1000 rows: a multiple of dt (rk4 needs one), at least the scenario's own interval.
  const double want = std::max(json_at(sc, "simulation.output_interval")->get<double>(), tf / 1000);
  sc["simulation"]["output_interval"] = std::max(1.0, std::round(want / dt)) * dt;
  const std::string dir = opt.out + "/tracks/" + s.tasks[t].name;
  const std::string tmp = dir + "/." + s.controllers[c].name + ".run";
  fs::create_directories(dir);
  fs::remove_all(tmp);
  RunOptions ro;
  ro.progress = false;
  run_to_dir(sc, tmp, ro);
  fs::rename(tmp + "/trajectory.csv", dir + "/" + s.controllers[c].name + ".csv");
  fs::remove_all(tmp);
}

}  // namespace benchmark_detail
}  // namespace usv
