// `usvbench compare`: the stages. (1) every input is checked and the claims
// and held-out runs are built before anything is written; (2) the objective's
// normalisers are fixed once, by the first controller at its start gains, and
// shared (so objectives compare across controllers); (3) every controller tunes
// its gains (experiments/tune/tune.hpp) in DIR/<name>/; (4) the tuned controllers run
// on the held-out draws through `montecarlo` (DIR/heldout/: common random
// numbers, paired statistics against the first controller); (5) the claims
// C1-C9 are evaluated under the printed/default and the tuned gains. Under
// usvbench-mpi every stage spreads its runs over the ranks and only the writer
// writes (the same code path as tune and montecarlo).
#include <chrono>
#include <filesystem>

#include "experiments/compare/internal.hpp"
#include "experiments/montecarlo/journal.hpp"
#include "experiments/montecarlo/montecarlo.hpp"
#include "experiments/io/output_dir.hpp"
#include "experiments/io/result_kind.hpp"
#include "experiments/reproduce/reproduce.hpp"
#include "experiments/exec/task_pool.hpp"
#include "experiments/sim/scenario.hpp"
#include "experiments/sweep/sweep.hpp"
#include "experiments/exec/task_distributor.hpp"
#include "experiments/tune/internal.hpp"

namespace usv {

namespace fs = std::filesystem;

namespace compare_detail {

namespace {

const char* const kClaimConfigs[] = {"binn_ntsm", "smc", "nftsm", "ntsm"};

// The scenario with controller c's section and, when given, its tuned gains.
json with_controller(const CompareSpec& s, std::size_t c, const json& scenario, const std::vector<std::vector<double>>& gains) {
  json spec = scenario;
  spec["controller"] = controller_section(s.controllers[c], scenario);
  if (!gains.empty()) spec = candidate_scenario(s.controllers[c].tune, spec, gains[c]);
  return spec;
}

// The held-out sweep: the test sweep's variables over the compare's base, one
// configuration per controller (its controller section with `gains`).
json heldout_sweep(const CompareSpec& s, const std::vector<std::vector<double>>& gains) {
  json sw = {{"description", "usvbench compare: held-out draws of every controller (common random numbers)"},
             {"base", s.base},
             {"runs", s.test_draws},
             {"seed", s.test_seed},
             {"keep", 0},
             {"variables", s.test_sweep.value("variables", json::array())}};
  if (s.test_sweep.contains("statistics")) sw["statistics"] = s.test_sweep["statistics"];
  json cs = json::array();
  for (std::size_t c = 0; c < s.controllers.size(); ++c)
    cs.push_back({{"name", s.controllers[c].name}, {"controller", with_controller(s, c, s.base, gains)["controller"]}});
  sw["configurations"] = cs;
  return sw;
}

}  // namespace

std::vector<ClaimRun> claims_plan(const CompareSpec& s, const std::vector<std::vector<double>>& gains) {
  std::vector<ClaimRun> plan;
  std::vector<std::pair<std::string, json>> scen = {{"straight", paper_scenario_json("paper_straight")}, {"circle", paper_scenario_json("paper_circle")}};
  for (int k = 0; k < 2; ++k) {
    json lim = scen[static_cast<std::size_t>(k)].second;
    lim["vessel"]["tau_u_max"] = kTauUMax;
    lim["vessel"]["tau_r_max"] = kTauRMax;
    scen.push_back({scen[static_cast<std::size_t>(k)].first + "_limited", lim});
  }
  for (auto& [name, sc] : scen)
    if (s.claims_t_final) sc["simulation"]["t_final"] = *s.claims_t_final;
  for (const auto& [name, sc] : scen)
    for (const char* cfg : kClaimConfigs)
      for (std::size_t c = 0; c < s.controllers.size(); ++c)
        if (s.controllers[c].name == cfg) plan.push_back({name + "/" + cfg, with_controller(s, c, sc, gains)});
  for (std::size_t c = 0; c < s.controllers.size(); ++c) {
    if (s.controllers[c].name != "binn_ntsm") continue;
    for (std::size_t k = 0; k < 2; ++k) {
      json spec = with_controller(s, c, scen[k].second, gains);
      spec["observer"] = {{"type", "ndob"}};
      plan.push_back({scen[k].first + "/binn_ntsm-ndob", spec});
    }
  }
  return plan;
}

}  // namespace compare_detail

using namespace compare_detail;

CompareResult compare(CompareSpec s, const CompareOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  resolve_threads(opt.threads);  // a bad --threads fails before anything is written
  TaskDistributor& dist = task_distributor(opt.threads);
  const bool writer = dist.is_writer();
  const std::size_t nc = s.controllers.size();

  // (1) Everything builds before anything is written.
  std::vector<std::vector<double>> start(nc);
  for (std::size_t c = 0; c < nc; ++c) {
    const TuneSpec& t = s.controllers[c].tune;
    for (const auto& p : t.params) start[c].push_back(p.start);
    for (const auto& d : t.discrete)
      for (const auto& k : d.keys) start[c].push_back(json_at(t.base, k)->get<double>());
  }
  std::vector<ClaimRun> printed_plan;
  if (s.claims) {
    printed_plan = claims_plan(s, {});
    for (const auto& r : printed_plan) {
      try {
        build_scenario(r.spec);
      } catch (const InputError& e) {
        throw InputError("claims (" + r.key + "): " + e.what());
      }
    }
  }
  try {
    sweep_from_json(heldout_sweep(s, start), s.base_dir);
  } catch (const InputError& e) {
    throw InputError(std::string("test: ") + e.what());
  }

  // (2) Shared normalisers: the first controller's start on the training draws.
  const TuneSpec& t0spec = s.controllers[0].tune;
  const auto norms = tune_detail::normalisers_from(t0spec, run_draws(t0spec, t0spec.train, start[0], opt.threads));
  Outputs out;
  out.normalisers = tune_detail::values(norms);
  for (auto& c : s.controllers) {
    json& terms = c.tune_source["objective"]["terms"];
    for (std::size_t i = 0; i < terms.size(); ++i)
      if (!terms[i].contains("scale") || terms[i]["scale"].is_null()) terms[i]["scale"] = out.normalisers[i];
    c.tune = tune_from_json(c.tune_source, s.base_dir);
  }

  // (3) Every controller tunes its own gains: same objective, draws and budget.
  if (writer) {  // the folder's own mark of an unfinished compare (experiments/io/result_kind.hpp)
    fs::create_directories(opt.out);
    write_file_atomic(opt.out + "/" + kComparePendingFile, "usvbench compare: unfinished until compare.json\n");
  }
  CompareResult res;
  std::vector<std::vector<double>> best(nc);
  for (std::size_t c = 0; c < nc; ++c) {
    TuneOptions to;
    to.out = opt.out + "/" + s.controllers[c].name;
    to.threads = opt.threads;
    to.resume = opt.resume;
    to.figures = opt.figures;
    to.progress = opt.progress;
    if (opt.progress && writer) std::fprintf(stderr, "compare: tuning %s\n", s.controllers[c].name.c_str());
    CompareControllerResult r{s.controllers[c].name, tune(s.controllers[c].tune, to), tuned_keys(s.controllers[c].tune)};
    best[c] = r.tune.best;
    res.controllers.push_back(r);
    if (!r.tune.complete) {
      res.complete = false;
      res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      return res;
    }
  }
  out.results = res.controllers;

  // (4) The held-out draws, common to every controller, through the Monte Carlo machinery.
  const std::string hdir = opt.out + "/heldout";
  const std::string hfile = opt.out + "/heldout_sweep.json";
  if (writer) {
    fs::create_directories(hdir);
    if (!opt.resume) fs::remove(hdir + "/" + kJournalFile);
    write_file_atomic(hfile, heldout_sweep(s, best).dump(2) + "\n");
  }
  dist.barrier();
  MonteCarloOptions mo;
  mo.sweep_path = hfile;
  mo.out = hdir;
  mo.threads = opt.threads;
  mo.resume = true;  // the journal was removed above unless resuming
  mo.figures = opt.figures;
  mo.progress = opt.progress;
  montecarlo(mo);
  if (writer) out.paired = load_json_file(hdir + "/paired.json");

  // (5) The claims under the printed/default and the tuned gains.
  if (s.claims) {
    const std::vector<ClaimRun> tuned_plan = claims_plan(s, best);
    for (const std::vector<ClaimRun>* plan : {static_cast<const std::vector<ClaimRun>*>(&printed_plan), &tuned_plan}) {
      const auto m = run_metrics(static_cast<long>(plan->size()), opt.threads,
                                 [plan](long i) { return (*plan)[static_cast<std::size_t>(i)].spec; });
      RunMetricsMap by_key;
      for (std::size_t i = 0; i < plan->size(); ++i) by_key[(*plan)[i].key] = m[i];
      (plan == &printed_plan ? out.claims_printed : out.claims_tuned) = evaluate_claims(by_key);
    }
    for (std::size_t i = 0; i < out.claims_tuned.size(); ++i)
      if (out.claims_tuned[i].verdict != out.claims_printed[i].verdict) res.changed_claims.push_back(out.claims_tuned[i].id);
  }
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.wall_seconds = res.wall_seconds;
  if (writer) {
    write_outputs(s, opt, out);
    fs::remove(opt.out + "/" + kComparePendingFile);
  }
  return res;
}

}  // namespace usv
