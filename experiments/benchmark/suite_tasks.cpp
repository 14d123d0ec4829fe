// The tasks of a suite file (docs/benchmark.md "Tasks") and their draws: each
// task is a base scenario with its `set` overrides and a horizon; its draws
// are runs of a sweep over that scenario (the suite's shared variables, then
// the task's), from a seed derived from the suite's seed and the task's index.
// Training draws are runs 0 .. train_draws - 1, held-out draws the runs after
// them; the check that no held-out draw equals a training draw compares the
// scenarios the draws run, so it holds whatever the files are called.
#include <cmath>
#include <set>

#include "core/json_file.hpp"
#include "core/random.hpp"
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
  if (name == "overall")
    fail_key(path, "name", "\"overall\" is reserved: the leaderboard's row of the task-weighted mean");
}

SuiteTask read_task(const json& e, std::size_t i, const json& shared_vars, const std::string& base_dir,
                    const SuiteProfile& prof, std::uint64_t seed) {
  const std::string path = "tasks." + std::to_string(i);
  if (!e.is_object()) throw InputError(path + ": must be an object {name, base, set, horizon, weight, variables}");
  ParamReader rd(e, path);
  SuiteTask t;
  rd("name", t.name);
  check_name(t.name, path, "task");
  t.weight = tune_detail::read_number(rd, "weight", false, 1.0);
  if (!(t.weight > 0) || t.weight > 1e6) fail_key(path, "weight", "must be in (0, 1e6] (got " + format_number(t.weight) + ")");
  const double horizon = tune_detail::read_number(rd, "horizon", true, 0);
  if (!(horizon > 0) || horizon > 1e6) fail_key(path, "horizon", "must be in (0, 1e6] s (got " + format_number(horizon) + ")");
  const json* base = rd.find("base");
  if (!base) fail_key(path, "base", "is required (a scenario object or a path to a scenario file)");
  json b = load_maybe_path(*base, base_dir, path + ".base");
  if (!b.is_object()) fail_key(path, "base", "must be a scenario object");
  if (const json* set = rd.find("set")) {
    if (!set->is_object()) fail_key(path, "set", "must be an object {dotted.key: value}");
    for (auto it = set->begin(); it != set->end(); ++it) {
      if (it.key().rfind("simulation.t_final", 0) == 0)
        fail_key(path + ".set", it.key().c_str(), "give the horizon as " + path + ".horizon");
      json_set(b, it.key(), it.value(), path + ".set");
    }
  }
  try {
    const json resolved = build_scenario(b).resolved();
    const double dt = json_at(resolved, "simulation.dt")->get<double>();
    b = resolved;
    b["simulation"]["t_final"] = on_grid(horizon * prof.horizon_scale, dt);
    t.scenario = build_scenario(b).resolved();
  } catch (const InputError& err) {
    throw InputError(path + ".base: " + err.what());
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
    RunDraw r = draw_run(t.sweep, d);
    r.scenario["controller"] = t.scenario["controller"];
    (d < prof.train_draws ? t.train : t.heldout).push_back(std::move(r));
  }
  return t;
}

void check_disjoint(const std::vector<SuiteTask>& tasks) {
  std::set<std::string> train;
  std::set<std::uint64_t> seeds;
  for (const auto& t : tasks)
    for (const auto& d : t.train) {
      train.insert(d.scenario.dump());
      seeds.insert(d.seed);
    }
  for (std::size_t i = 0; i < tasks.size(); ++i)
    for (std::size_t d = 0; d < tasks[i].heldout.size(); ++d) {
      const RunDraw& h = tasks[i].heldout[d];
      if (train.count(h.scenario.dump()) || seeds.count(h.seed))
        throw InputError("tasks." + std::to_string(i) + ": held-out draw " + std::to_string(d) + " (seed " +
                         std::to_string(h.seed) +
                         ") runs the same scenario as a training draw: held-out draws must never be trained on "
                         "(give the task variables that vary, or another seed)");
    }
}

}  // namespace benchmark_detail
}  // namespace usv
