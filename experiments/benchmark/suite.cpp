// Reading and checking a suite file (docs/benchmark.md "The suite file"). Every
// controller's gains are read as the parameters of an ordinary tune file on
// every task's scenario, so the tune machinery checks every key and the whole
// box on every task; errors name the key in the suite file.
#include <cmath>
#include <filesystem>
#include <optional>
#include <set>

#include "core/interrupt.hpp"
#include "core/json_file.hpp"
#include "experiments/benchmark/suite_read.hpp"
#include "experiments/sim/scenario.hpp"
#include "experiments/tune/spec_read.hpp"

namespace usv {

namespace fs = std::filesystem;
using namespace benchmark_detail;

namespace {

long read_count(ParamReader& r, const char* key, long def, long lo, long hi) {
  const double v = tune_detail::read_number(r, key, false, static_cast<double>(def));
  if (!(v >= static_cast<double>(lo) && v <= static_cast<double>(hi)) || std::floor(v) != v)
    fail_key(r.path(), key, "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "] (got " +
                                format_number(v) + ")");
  return static_cast<long>(v);
}

SuiteProfile read_profile(const json& j, const std::string& path) {
  if (!j.is_object()) throw InputError(path + ": must be an object {budget, tuning_seeds, train_draws, heldout, horizon_scale}");
  ParamReader r(j, path);
  SuiteProfile p;
  p.budget = read_count(r, "budget", p.budget, 1, 1000000);
  p.tuning_seeds = read_count(r, "tuning_seeds", p.tuning_seeds, 1, 1000);
  p.train_draws = read_count(r, "train_draws", p.train_draws, 1, 100000);
  p.heldout = read_count(r, "heldout", p.heldout, 1, 10000000);
  p.horizon_scale = tune_detail::read_number(r, "horizon_scale", false, 1.0);
  if (!(p.horizon_scale > 0 && p.horizon_scale <= 1))
    fail_key(path, "horizon_scale", "must be in (0, 1] (got " + format_number(p.horizon_scale) + ")");
  r.finish();
  return p;
}

// Rethrows a tune-file error with the suite's key path.
[[noreturn]] void rethrow_for(const InputError& e, const std::string& path, const std::string& task) {
  std::string m = e.what();
  for (const char* sect : {"parameters", "objective", "optimizer"})
    if (m.rfind(sect, 0) == 0) {
      if (std::string(sect) == "parameters") throw InputError(path + "." + m + " (on task " + task + ")");
      throw InputError(m + " (controller " + path + ", task " + task + ")");
    }
  throw InputError(path + " (task " + task + "): " + m);
}

// A name as a case-insensitive file system sees it.
std::string folded(std::string n) {
  for (char& ch : n)
    if (ch >= 'A' && ch <= 'Z') ch = static_cast<char>(ch - 'A' + 'a');
  return n;
}

// A key of `controller` that a parameter also tunes would be overwritten by the tune.
void check_fixed_not_tuned(const json& fixed, const json& params, const std::string& path) {
  for (std::size_t k = 0; k < params.size(); ++k) {
    const json& p = params[k];
    if (!p.is_object()) continue;
    std::vector<std::string> keys;
    if (p.contains("key") && p["key"].is_string()) keys.push_back(p["key"].get<std::string>());
    if (p.contains("keys") && p["keys"].is_array())
      for (const auto& x : p["keys"])
        if (x.is_string()) keys.push_back(x.get<std::string>());
    for (const auto& key : keys) {
      if (key.rfind("controller.", 0) != 0) continue;
      const std::string sub = key.substr(11);
      // Without its own `start` the tune starts at the section's value, the fixed one (the
      // way to give a start to a controller with no defaults, e.g. one written in Python);
      // with one, the fixed value would never be used.
      if (json_at(fixed, sub) && p.contains("start"))
        fail_key(path + ".controller", sub.c_str(),
                 "is also tuned with a start (" + path + ".parameters." + std::to_string(k) +
                     ".start): the fixed value would never be used; drop one of them");
    }
  }
}

// What of a draw's scenario a controller's build reads besides its own
// section: the scenario without the sections only the plant's surroundings
// read (the first controller's whole build checks those on every draw).
std::string controller_key(json spec) {
  for (const char* k : {"disturbance", "current", "sensors", "initial", "model_error", "reference", "metrics"})
    spec.erase(k);
  if (spec.contains("simulation") && spec["simulation"].is_object()) spec["simulation"].erase("seed");
  return spec.dump();
}

// The draws a suite holds in memory, bounded before any is drawn (docs/benchmark.md "Sizes").
void check_draw_count(const Suite& s, std::size_t tasks) {
  const double per_task = static_cast<double>(s.profile.train_draws) + static_cast<double>(s.profile.heldout);
  const double total = per_task * static_cast<double>(tasks);
  if (total > static_cast<double>(kMaxSuiteDraws))
    throw InputError("profiles." + s.profile_name + ".heldout (or --heldout) and profiles." + s.profile_name +
                     ".train_draws: " + std::to_string(tasks) + " tasks x (" + std::to_string(s.profile.train_draws) +
                     " + " + std::to_string(s.profile.heldout) + ") draws = " + format_number(total) +
                     " draws, more than one suite holds (" + std::to_string(kMaxSuiteDraws) +
                     "; every draw keeps its resolved scenario in memory)");
}

}  // namespace

json controller_scenario(const Suite& s, std::size_t c, std::size_t t, const json& draw_scenario,
                         const std::vector<double>* gains) {
  json spec = draw_scenario;
  spec["controller"] = task_controller_section(s.controllers[c].type, s.controllers[c].fixed, draw_scenario);
  if (gains) spec = candidate_scenario(s.controllers[c].tune[t], spec, *gains);
  return spec;
}

std::vector<double> start_gains(const Suite& s, std::size_t c) {
  const TuneSpec& t = s.controllers[c].tune[0];
  std::vector<double> x;
  for (const auto& p : t.params) x.push_back(p.start);
  for (const auto& d : t.discrete)
    for (const auto& k : d.keys) x.push_back(json_at(t.base, k)->get<double>());
  return x;
}

long family_size(const Suite& s) {
  return static_cast<long>(s.controllers.size() - 1) * static_cast<long>(s.tasks.size() + 1);
}

Suite suite_from_json(const json& j, const std::string& base_dir, const SuiteOverrides& o) {
  if (!j.is_object()) throw InputError("suite: must be a JSON object");
  Suite s;
  ParamReader rd(j, "");
  rd.accept("description");
  if (const json* v = rd.find("seed"); v && !v->is_number())
    fail_key("", "seed", std::string("must be an integer in [0, 18446744073709551615], not ") + v->type_name());
  s.seed = tune_detail::read_seed(rd, "seed", 1);
  if (o.seed) s.seed = *o.seed;

  const json* st = rd.find("statistics");
  if (st) {
    if (!st->is_object()) fail_key("", "statistics", "must be an object {alpha, family}");
    ParamReader sr(*st, "statistics");
    s.alpha = tune_detail::read_number(sr, "alpha", false, s.alpha);
    if (!(s.alpha > 0 && s.alpha < 1)) fail_key("statistics", "alpha", "must be in (0, 1) (got " + format_number(s.alpha) + ")");
    std::string fam = "baselines x (tasks + overall)";
    sr("family", fam);
    if (fam != "baselines x (tasks + overall)")
      fail_key("statistics", "family", "\"" + fam + "\": the one primary family is \"baselines x (tasks + overall)\"");
    sr.finish();
  }

  const json* pr = rd.find("profiles");
  if (!pr || !pr->is_object()) fail_key("", "profiles", "is required: {\"quick\": {...}, \"full\": {...}}");
  for (auto it = pr->begin(); it != pr->end(); ++it)
    if (it.key() != "quick" && it.key() != "full")
      throw InputError("profiles." + it.key() + ": unknown profile (the profiles are quick and full)");
  for (const char* p : {"quick", "full"})
    if (!pr->contains(p)) fail_key("profiles", p, "is required");
  if (o.profile != "quick" && o.profile != "full")
    throw InputError("--profile: must be quick or full (got \"" + o.profile.substr(0, 64) + "\")");
  s.profile_name = o.profile;
  s.profile = read_profile((*pr)[o.profile], "profiles." + o.profile);
  read_profile((*pr)[o.profile == "quick" ? "full" : "quick"], std::string("profiles.") + (o.profile == "quick" ? "full" : "quick"));
  if (o.budget) s.profile.budget = *o.budget;
  if (o.tuning_seeds) s.profile.tuning_seeds = *o.tuning_seeds;
  if (o.heldout) s.profile.heldout = *o.heldout;

  json shared = json::array();
  if (const json* v = rd.find("variables")) {
    if (!v->is_array()) fail_key("", "variables", "must be an array of sweep variables applied to every task");
    shared = *v;
  }
  const json* ts = rd.find("tasks");
  if (!ts || !ts->is_array() || ts->empty()) fail_key("", "tasks", "must be a non-empty array of tasks");
  check_draw_count(s, ts->size());
  std::set<std::string> tnames;
  for (std::size_t i = 0; i < ts->size(); ++i) {
    s.tasks.push_back(read_task((*ts)[i], i, shared, base_dir, s.profile, s.seed));
    if (!tnames.insert(folded(s.tasks.back().name)).second)
      fail_key("tasks." + std::to_string(i), "name", "\"" + s.tasks.back().name +
                                                         "\": duplicate task name (names that differ only in case "
                                                         "collide as folder names)");
  }
  check_disjoint(s.tasks);

  const json* objective = rd.find("objective");
  if (!objective) fail_key("", "objective", "is required: {terms: [{metric, weight}], constraints, divergence_penalty, censored_score}");
  json optimizer = json::object();
  if (const json* oj = rd.find("optimizer")) {
    if (!oj->is_object()) fail_key("", "optimizer", "must be an object");
    for (const char* k : {"budget", "seed"})
      if (oj->contains(k))
        fail_key("optimizer", k, std::string("is set by the profile (budget) and the suite's seed (tuning seed k is seed + k)"));
    optimizer = *oj;
  }
  const json* cs = rd.find("controllers");
  if (!cs || !cs->is_array() || cs->size() < 2)
    fail_key("", "controllers", "must be an array of at least two {name, type, controller, parameters}");
  std::set<std::string> cnames;
  for (std::size_t i = 0; i < cs->size(); ++i) {
    const std::string path = "controllers." + std::to_string(i);
    const json& e = (*cs)[i];
    if (!e.is_object()) throw InputError(path + ": must be an object {name, type, controller, parameters}");
    ParamReader cr(e, path);
    SuiteController c;
    cr("type", c.type);
    if (c.type.empty()) fail_key(path, "type", "is required (a controller type: binn_ntsm, ntsm, smc, nftsm)");
    c.name = c.type;
    cr("name", c.name);
    check_name(c.name, path, "controller");
    if (!cnames.insert(folded(c.name)).second)
      fail_key(path, "name", "\"" + c.name + "\": duplicate controller name (names that differ only in case collide "
                                             "as folder names)");
    c.fixed = json::object();
    if (const json* f = cr.find("controller")) {
      if (!f->is_object()) fail_key(path, "controller", "must be an object of fixed controller keys");
      if (f->contains("type")) fail_key(path + ".controller", "type", "give the type as " + path + ".type");
      c.fixed = *f;
    }
    const json* params = cr.find("parameters");
    if (!params || !params->is_array() || params->empty())
      fail_key(path, "parameters", "must be a non-empty array of tune parameters (docs/tuning.md)");
    for (std::size_t k = 0; k < params->size(); ++k) {
      const json& p = (*params)[k];
      if (p.is_object() && p.contains("key") && p["key"].is_string() &&
          p["key"].get<std::string>().rfind("controller.", 0) != 0)
        fail_key(path + ".parameters." + std::to_string(k), "key", "only controller gains (controller.*) are tuned");
    }
    cr.finish();
    check_fixed_not_tuned(c.fixed, *params, path);
    for (const auto& t : s.tasks) {
      json tj = {{"base", t.scenario}, {"controller", task_controller_section(c.type, c.fixed, t.scenario)},
                 {"parameters", *params}, {"objective", *objective}, {"optimizer", optimizer}};
      try {
        c.tune.push_back(tune_from_json(tj, base_dir));
      } catch (const InputError& err) {
        rethrow_for(err, path, t.name);
      }
    }
    if (tuned_keys(c.tune[0]) != tuned_keys(c.tune.back())) fail_key(path, "parameters", "must tune the same keys on every task");
    s.controllers.push_back(std::move(c));
  }
  s.proposed = s.controllers[0].name;
  if (const json* p = rd.find("proposed")) {
    if (!p->is_string() || p->get<std::string>() != s.proposed)
      fail_key("", "proposed", "must name the first controller (\"" + s.proposed + "\"): the proposed law comes first");
  }
  rd.finish();
  s.optimizer = s.controllers[0].tune[0].optimizer;

  // Every draw of every task builds with every controller at its start gains.
  // The first controller builds every draw whole; another controller's build
  // differs from it only in what the controller reads (its section, the
  // vessel, the guidance, the observer, the integration settings), so it is
  // built once per distinct value of those (controller_key).
  std::vector<std::set<std::string>> built(s.controllers.size());
  for (std::size_t t = 0; t < s.tasks.size(); ++t)
    for (std::size_t c = 0; c < s.controllers.size(); ++c) {
      const auto x = start_gains(s, c);
      for (const auto* set : {&s.tasks[t].train, &s.tasks[t].heldout})
        for (std::size_t d = 0; d < set->size(); ++d) {
          throw_if_interrupted();  // a large suite's set-up stops promptly on SIGINT / SIGTERM
          std::optional<Scenario> sc;
          try {
            const json spec = controller_scenario(s, c, t, (*set)[d].scenario, &x);
            if (c == 0 || built[c].insert(controller_key(spec)).second) sc.emplace(build_scenario(spec));
          } catch (const InputError& err) {
            throw InputError("tasks." + std::to_string(t) + ".variables: " + (set == &s.tasks[t].train ? "training" : "held-out") +
                             " draw " + std::to_string(d) + " under controller " + s.controllers[c].name + ": " + err.what());
          }
          if (sc && t == 0 && d == 0 && set == &s.tasks[t].train) check_metrics_defined(s, c, *sc->controller);
        }
    }

  json src_tasks = json::array();
  for (const auto& t : s.tasks)
    src_tasks.push_back({{"name", t.name}, {"weight", t.weight}, {"scenario", t.scenario}, {"sweep", t.sweep.source}});
  s.source = {{"tasks", src_tasks}, {"controllers", *cs}, {"objective", *objective}, {"optimizer", optimizer},
              {"alpha", s.alpha}, {"seed", s.seed}, {"profile", s.profile_name},
              {"sizes", {s.profile.budget, s.profile.tuning_seeds, s.profile.train_draws, s.profile.heldout, s.profile.horizon_scale}}};
  return s;
}

Suite load_suite(const std::string& path, const SuiteOverrides& o) {
  return suite_from_json(load_json_file(path), fs::path(path).parent_path().string(), o);
}

}  // namespace usv
