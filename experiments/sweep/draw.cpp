// The draws of one Monte Carlo run (draw_run): each variable from its own
// stream of the run's seed, applied to the base scenario. Parsing and checking
// the sweep file, and configured_scenario: sweep.cpp.
#include <cmath>

#include "core/random.hpp"
#include "experiments/sim/scenario.hpp"
#include "experiments/sweep/sweep.hpp"

namespace usv {

namespace {

bool condition_holds(const json& scenario, const RandomVariable& v) {
  for (const auto& [k, val] : v.only_if) {
    const json* at = json_at(scenario, k);
    if (!at || *at != val) return false;
  }
  return true;
}

}  // namespace

RunDraw draw_run(const Sweep& s, long run) {
  RunDraw d;
  d.seed = run_seed(s.seed, run);
  d.scenario = s.base;
  // Each variable has its own stream, so adding a variable never changes the others' draws.
  for (std::size_t i = 0; i < s.variables.size(); ++i) {
    const RandomVariable& v = s.variables[i];
    rng::Rng g(d.seed, "montecarlo-variable", i);
    json value;
    std::string shown;
    if (v.distribution == "choice") {
      std::size_t k = 0;
      if (v.weights.empty()) {
        k = static_cast<std::size_t>(g.below(v.values.size()));
      } else {
        double total = 0;
        for (double w : v.weights) total += w;
        double u = g.uniform() * total;
        for (k = 0; k + 1 < v.weights.size() && u >= v.weights[k]; ++k) u -= v.weights[k];
      }
      value = v.values[k];
      shown = std::to_string(k);
    } else {
      double x = 0;
      if (v.distribution == "uniform") x = g.uniform(v.a, v.b);
      else if (v.distribution == "normal") x = g.normal(v.a, v.b);
      else x = std::exp(g.normal(v.a, v.b));
      if (v.relative) {
        const json* base = json_at(d.scenario, v.key);
        if (!base || !base->is_number())
          throw InputError("variables." + std::to_string(i) + ".key: " + v.key +
                           " has no numeric base value for a relative draw");
        x = base->get<double>() * (1.0 + x);
      }
      value = x;
      shown = format_number(x);
    }
    if (!condition_holds(d.scenario, v)) {
      d.values.push_back("");
      continue;
    }
    json_set(d.scenario, v.key, value, "variables." + std::to_string(i));
    d.assignments.emplace_back(v.key, value);
    d.values.push_back(shown);
  }
  d.scenario["simulation"]["seed"] = d.seed;
  return d;
}

}  // namespace usv
