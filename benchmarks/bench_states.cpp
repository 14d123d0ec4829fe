#include "benchmarks/bench_states.hpp"

#include <algorithm>
#include <cmath>

#include "integrators/rk4.hpp"

namespace usv {

namespace {

bool builds(const json& scenario) {
  try {
    (void)build_scenario(scenario);
    return true;
  } catch (const InputError&) {
    return false;
  }
}

// The base section with its type replaced (and `drop` keys removed) if the
// plug-in accepts it, else {"type": name}.
json section_for(const json& base, const char* section, const std::string& name, const char* drop) {
  json s = base.contains(section) ? base[section] : json::object();
  s["type"] = name;
  if (drop) s.erase(drop);
  json j = base;
  j[section] = s;
  if (builds(j)) return s;
  return json{{"type", name}};
}

}  // namespace

std::string BenchConfig::controller_label() const {
  return derivatives == "-" ? controller : controller + "." + derivatives;
}

const std::vector<std::string>& derivative_modes() {
  static const std::vector<std::string> modes = {"binn", "exact", "filtered"};
  return modes;
}

json bench_scenario_json(const BenchConfig& c, const json& base) {
  json j = base;
  j["controller"] = section_for(base, "controller", c.controller, "derivatives");
  if (c.derivatives != "-") j["controller"]["derivatives"] = c.derivatives;
  j["observer"] = section_for(j, "observer", c.observer, nullptr);
  return j;
}

std::vector<BenchConfig> bench_configs() {
  const json base = paper_scenario_json("paper_straight");
  std::vector<BenchConfig> out;
  for (const auto& [cname, cdesc] : controller_registry().list()) {
    json j = base;
    j["controller"] = section_for(base, "controller", cname, "derivatives");
    const json resolved = build_scenario(j).controller->to_json();
    std::vector<std::string> modes;
    if (resolved.contains("derivatives")) {
      for (const auto& m : derivative_modes()) {
        json k = j;
        k["controller"]["derivatives"] = m;
        if (builds(k)) modes.push_back(m);
      }
    } else {
      modes.push_back("-");
    }
    for (const auto& m : modes)
      for (const auto& [oname, odesc] : observer_registry().list()) out.push_back({cname, m, oname});
  }
  return out;
}

BenchLoop::BenchLoop(const json& scenario_json)
    : scenario(std::make_unique<Scenario>(build_scenario(scenario_json))),
      loop(std::make_unique<ClosedLoop>(*scenario)) {}

RecordedStates record_states(const ClosedLoop& loop, int n) {
  const SimulationParams& sp = loop.scenario().sim;
  const long N = sp.steps();
  const long every = std::max(1L, N / std::max(1, n));
  RecordedStates rec;
  StateVec x = loop.initial_state(), k1(loop.size());
  Rk4Workspace<StateVec> ws(loop.size());
  auto f = [&loop](double t, const StateVec& y, StateVec& dy) { loop.derivative(t, y, dy); };
  auto sane = [&](const StateVec& v) {
    for (int i = 0; i < v.size(); ++i)
      if (!std::isfinite(v[i]) || std::fabs(v[i]) > sp.divergence_bound) return false;
    return true;
  };
  for (long k = 0; k < N; ++k) {
    const double t = k * sp.dt;
    f(t, x, k1);
    if (!sane(k1) || !sane(x)) {
      rec.diverged = true;
      break;
    }
    // Keep the state at the middle of each interval of `every` steps.
    if (k % every == every / 2) {
      rec.t.push_back(t);
      rec.x.push_back(x);
    }
    rk4_step(f, t, sp.dt, x, k1, ws);
  }
  return rec;
}

}  // namespace usv
