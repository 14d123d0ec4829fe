// The tasks of a suite file (docs/benchmark.md "Tasks") and their draws: each
// task is a base scenario with its `set` overrides and a horizon; its draws
// are runs of a sweep over that scenario (the suite's shared variables, then
// the task's), from a seed derived from the suite's seed and the task's index.
// Training draws are runs 0 .. train_draws - 1, held-out draws the runs after
// them; the check that no held-out draw equals a training draw (or another
// held-out draw of its task) compares the runs the draws are: the resolved
// scenarios, without simulation.seed when nothing in them consumes the seed,
// so it holds whatever the files are called.
#include <cmath>
#include <map>
#include <set>

#include "core/interrupt.hpp"
#include "core/json_file.hpp"
#include "core/random.hpp"
#include "disturbances/sinusoids.hpp"
#include "experiments/benchmark/internal.hpp"
#include "experiments/benchmark/suite_read.hpp"
#include "experiments/sim/scenario.hpp"
#include "experiments/tune/spec_read.hpp"

namespace usv {
namespace benchmark_detail {

namespace {

// The horizon on the dt grid: t_final = round(horizon * scale / dt) dt, at least one step.
double on_grid(double horizon, double dt) {
  const double steps = std::max(1.0, std::round(horizon / dt));
  return steps * dt;
}

}  // namespace

void check_name(const std::string& name, const std::string& path, const char* what) {
  if (name.empty() || name.size() > 64 ||
      name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_") != std::string::npos)
    fail_key(path, "name", std::string("\"") + name.substr(0, 64) + "\": 1 to 64 letters, digits and _ (a " + what +
                               " name becomes a folder and a CSV field)");
  std::string lower = name;
  for (char& ch : lower)
    if (ch >= 'A' && ch <= 'Z') ch = static_cast<char>(ch - 'A' + 'a');
  if (lower == "overall")
    fail_key(path, "name", "\"" + name + "\" is reserved (in any case): the leaderboard's row of the task-weighted mean");
}

SuiteTask read_task(const json& e, std::size_t i, const json& shared_vars, const std::string& base_dir,
                    const SuiteProfile& prof, std::uint64_t seed) {
  const std::string path = "tasks." + std::to_string(i);
  if (!e.is_object()) throw InputError(path + ": must be an object {name, base, set, horizon, weight, variables}");
  ParamReader rd(e, path);
  SuiteTask t;
  rd("name", t.name);
  check_name(t.name, path, "task");
  // tuned/<controller>/ holds <task>.json beside seed<k>.json (one per tuning seed).
  if (t.name.size() > 4 && t.name.compare(0, 4, "seed") == 0 &&
      t.name.find_first_not_of("0123456789", 4) == std::string::npos)
    fail_key(path, "name", "\"" + t.name + "\" is reserved: tuned/<controller>/seed<k>.json is tuning seed k's file");
  t.weight = tune_detail::read_number(rd, "weight", false, 1.0);
  if (!(t.weight > 0) || t.weight > 1e6) fail_key(path, "weight", "must be in (0, 1e6] (got " + format_number(t.weight) + ")");
  const double horizon = tune_detail::read_number(rd, "horizon", true, 0);
  if (!(horizon > 0) || horizon > 1e6) fail_key(path, "horizon", "must be in (0, 1e6] s (got " + format_number(horizon) + ")");
  const json* base = rd.find("base");
  if (!base) fail_key(path, "base", "is required (a scenario object or a path to a scenario file)");
  json b;
  try {  // a missing or malformed file names the key that gives it
    b = load_maybe_path(*base, base_dir, path + ".base");
  } catch (const InputError& err) {
    const std::string m = err.what();
    throw InputError(m.rfind(path + ".base", 0) == 0 ? m : path + ".base: " + m);
  }
  if (!b.is_object()) fail_key(path, "base", "must be a scenario object");
  const json* set = rd.find("set");
  if (set) {
    if (!set->is_object()) fail_key(path, "set", "must be an object {dotted.key: value}");
    for (auto it = set->begin(); it != set->end(); ++it) {
      if (it.key().rfind("simulation.t_final", 0) == 0)
        fail_key(path + ".set", it.key().c_str(), "give the horizon as " + path + ".horizon");
      json_set(b, it.key(), it.value(), path + ".set");
    }
  }
  // The base (with its overrides) first, then the horizon: each error names its own key.
  try {
    b = build_scenario(b).resolved();
  } catch (const InputError& err) {
    throw InputError(path + ".base" + (set ? " (with " + path + ".set)" : std::string()) + ": " + err.what());
  }
  const double tf = on_grid(horizon * prof.horizon_scale, json_at(b, "simulation.dt")->get<double>());
  b["simulation"]["t_final"] = tf;
  try {
    t.scenario = build_scenario(b).resolved();
  } catch (const InputError& err) {
    throw InputError(path + ".horizon: " + format_number(horizon) + " s x horizon_scale " +
                     format_number(prof.horizon_scale) + " gives t_final " + format_number(tf) + " s: " + err.what());
  }
  json vars = shared_vars;
  if (const json* v = rd.find("variables")) {
    if (!v->is_array()) fail_key(path, "variables", "must be an array of sweep variables (docs/montecarlo.md)");
    for (const auto& x : *v) vars.push_back(x);
  }
  for (std::size_t k = 0; k < vars.size(); ++k) {
    const json* key = vars[k].is_object() && vars[k].contains("key") ? &vars[k]["key"] : nullptr;
    if (key && key->is_string() && key->get<std::string>().rfind("controller", 0) == 0)
      fail_key(path, "variables", "\"" + key->get<std::string>() +
                                      "\": controller keys are the controllers' own (tuned or fixed), not draws");
    if (key && key->is_string() && key->get<std::string>().rfind("simulation.t_final", 0) == 0)
      fail_key(path, "variables", "the horizon is " + path + ".horizon, not a draw");
  }
  rd.finish();
  const long n = prof.train_draws + prof.heldout;
  json sw = {{"description", "usvbench benchmark: the draws of task " + t.name},
             {"base", t.scenario},
             {"runs", n},
             {"seed", rng::derive_seed(seed, "benchmark-task", i)},
             {"keep", 0},
             {"configurations", json::array({{{"name", "draws"}, {"controller", t.scenario["controller"]}}})},
             {"variables", vars}};
  try {
    t.sweep = sweep_from_json(sw, base_dir);
  } catch (const InputError& err) {
    throw InputError(path + " (variables: the suite's shared ones first, then the task's): " + err.what());
  }
  for (long d = 0; d < n; ++d) {
    throw_if_interrupted();  // a large suite's set-up stops promptly on SIGINT / SIGTERM
    RunDraw r = draw_run(t.sweep, d);
    r.scenario["controller"] = t.scenario["controller"];
    (d < prof.train_draws ? t.train : t.heldout).push_back(std::move(r));
  }
  return t;
}

namespace {

// Whether a random disturbance family draws anything: gauss_markov with sigma 0 in every
// channel, or random_sinusoids with no term in any channel, is the same signal for every
// seed. An absent key (the family's default) counts as drawing.
bool disturbance_draws(const json& scenario, const std::string& type) {
  if (type == "gauss_markov") {
    const json* sigma = json_at(scenario, "disturbance.sigma");
    if (!sigma || !sigma->is_array()) return true;
    for (const auto& v : *sigma)
      if (!v.is_number() || v.get<double>() != 0) return true;
    return false;
  }
  if (type == "random_sinusoids") {
    for (const char* ch : kSinusoidChannels) {
      const json* n = json_at(scenario, std::string("disturbance.") + ch + ".count");
      if (!n || !n->is_number() || n->get<double>() != 0) return true;
    }
    return false;
  }
  return true;  // wave_spectrum (random phases) and plug-in types
}

}  // namespace

bool seed_consumed(const json& scenario) {
  const json* d = json_at(scenario, "disturbance.type");
  if (d && d->is_string() && d->get<std::string>() != "none" && d->get<std::string>() != "sinusoids" &&
      disturbance_draws(scenario, d->get<std::string>()))
    return true;
  const json* c = json_at(scenario, "current.type");
  if (c && c->is_string() && c->get<std::string>() == "gauss_markov")
    for (const char* k : {"current.speed_std", "current.direction_std"})
      if (const json* v = json_at(scenario, k); v && v->is_number() && v->get<double>() > 0) return true;
  for (const char* k : {"sensors.position_std", "sensors.heading_std", "sensors.velocity_std", "sensors.rate_std"})
    if (const json* v = json_at(scenario, k); v && v->is_number() && v->get<double>() > 0) return true;
  return false;
}

std::string draw_identity(const RunDraw& d) {
  if (seed_consumed(d.scenario)) return d.scenario.dump();
  json j = d.scenario;
  j["simulation"].erase("seed");
  return j.dump();
}

namespace {

struct DrawAt {
  std::size_t task, index;
  bool heldout;
};

std::string draw_name(const std::vector<SuiteTask>& tasks, const DrawAt& a) {
  return "tasks." + std::to_string(a.task) + " (" + tasks[a.task].name + ") " + (a.heldout ? "held-out" : "training") +
         " draw " + std::to_string(a.index);
}

}  // namespace

void check_disjoint(const std::vector<SuiteTask>& tasks) {
  // Identities by hash; a hash hit is confirmed on the identities themselves.
  std::map<std::string, DrawAt> train;
  std::set<std::uint64_t> seeds;
  auto identity = [&](const DrawAt& a) {
    const SuiteTask& t = tasks[a.task];
    return draw_identity(a.heldout ? t.heldout[a.index] : t.train[a.index]);
  };
  for (std::size_t i = 0; i < tasks.size(); ++i)
    for (std::size_t d = 0; d < tasks[i].train.size(); ++d) {
      throw_if_interrupted();
      train.emplace(fnv_hex(draw_identity(tasks[i].train[d])), DrawAt{i, d, false});
      seeds.insert(tasks[i].train[d].seed);
    }
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    std::map<std::string, std::size_t> own;
    for (std::size_t d = 0; d < tasks[i].heldout.size(); ++d) {
      throw_if_interrupted();
      const RunDraw& h = tasks[i].heldout[d];
      const DrawAt at{i, d, true};
      const std::string id = draw_identity(h), key = fnv_hex(id);
      const std::string why = seed_consumed(h.scenario)
                                  ? ""
                                  : " (nothing in it consumes simulation.seed: no random disturbance, no Gauss-Markov "
                                    "current, no sensor noise, so draws that differ only in their seed are the same run)";
      if (seeds.count(h.seed))
        throw InputError(draw_name(tasks, at) + " (seed " + std::to_string(h.seed) +
                         ") has the run seed of a training draw: held-out draws must never be trained on");
      if (auto it = train.find(key); it != train.end() && identity(it->second) == id)
        throw InputError(draw_name(tasks, at) + " runs the same simulation as " + draw_name(tasks, it->second) +
                         ": held-out draws equal training draws" + why +
                         "; give the task variables that vary (continuous distributions), or something random");
      if (auto it = own.find(key); it != own.end() && identity(DrawAt{i, it->second, true}) == id)
        throw InputError(draw_name(tasks, at) + " runs the same simulation as held-out draw " +
                         std::to_string(it->second) + ": held-out draws are not independent" + why +
                         "; give the task variables that vary (continuous distributions), or something random");
      own.emplace(key, d);
    }
  }
}

}  // namespace benchmark_detail
}  // namespace usv
