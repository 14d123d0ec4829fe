#include "experiments/sweep.hpp"

#include <cmath>
#include <filesystem>

#include "core/random.hpp"
#include "experiments/scenario.hpp"

namespace usv {

namespace fs = std::filesystem;

namespace {

json load_maybe_path(const json& j, const std::string& base_dir, const std::string& what) {
  if (j.is_string()) {
    fs::path p(j.get<std::string>());
    if (p.is_relative()) p = fs::path(base_dir) / p;
    return load_json_file(p.string());
  }
  if (!j.is_object()) throw InputError(what + ": must be a scenario object or a path to one");
  return j;
}

RandomVariable parse_variable(const json& v, const std::string& path) {
  if (!v.is_object()) throw InputError(path + ": must be an object {key, distribution, ...}");
  RandomVariable r;
  ParamReader rd(v, path);
  rd("key", r.key);
  rd("distribution", r.distribution);
  if (r.key.empty()) fail_key(path, "key", "is required (a dotted scenario key, e.g. initial.eta.0)");
  require_one_of(path, "distribution", r.distribution, {"uniform", "normal", "lognormal", "choice"});
  rd("relative", r.relative);
  if (r.distribution == "uniform") {
    rd("low", r.a);
    rd("high", r.b);
    if (!(r.b >= r.a)) fail_key(path, "high", "must be >= low");
  } else if (r.distribution == "normal") {
    r.b = 1.0;
    rd("mean", r.a);
    rd("std", r.b);
    require_nonnegative(path, "std", r.b);
  } else if (r.distribution == "lognormal") {
    r.b = 1.0;
    rd("mu", r.a);
    rd("sigma", r.b);
    require_nonnegative(path, "sigma", r.b);
  } else {
    const json* vals = rd.find("values");
    if (!vals || !vals->is_array() || vals->empty()) fail_key(path, "values", "must be a non-empty array");
    r.values = *vals;
    rd("weights", r.weights);
    if (!r.weights.empty() && r.weights.size() != r.values.size())
      fail_key(path, "weights", "must have as many entries as values");
    for (double w : r.weights)
      if (!(w >= 0)) fail_key(path, "weights", "entries must be >= 0");
    if (r.relative) fail_key(path, "relative", "does not apply to choice");
  }
  if (const json* c = rd.find("only_if")) {
    if (!c->is_object()) fail_key(path, "only_if", "must be an object {dotted.key: value}");
    for (auto it = c->begin(); it != c->end(); ++it) r.only_if.emplace_back(it.key(), it.value());
  }
  rd.finish();
  return r;
}

}  // namespace

std::uint64_t run_seed(std::uint64_t master, long run) {
  return rng::derive_seed(master, "montecarlo-run", static_cast<std::uint64_t>(run));
}

Sweep sweep_from_json(const json& j, const std::string& base_dir) {
  if (!j.is_object()) throw InputError("sweep: must be a JSON object");
  Sweep s;
  ParamReader rd(j, "");
  rd.accept("description");
  const json* base = rd.find("base");
  if (!base) throw InputError("base: is required (a scenario object or a path to a scenario file)");
  s.base = load_maybe_path(*base, base_dir, "base");
  build_scenario(s.base);  // validate early, naming the key
  double runs = static_cast<double>(s.runs);
  rd("runs", runs);
  if (!(runs >= 1) || std::floor(runs) != runs) fail_key("", "runs", "must be a positive integer");
  s.runs = static_cast<long>(runs);
  if (const json* seed = rd.find("seed")) {
    if (!seed->is_number_unsigned()) fail_key("", "seed", "must be a non-negative integer");
    s.seed = seed->get<std::uint64_t>();
  }
  rd("keep", s.keep);
  if (s.keep < 0) fail_key("", "keep", "must be >= 0");
  const json* configs = rd.find("configurations");
  if (!configs || !configs->is_array() || configs->empty())
    throw InputError("configurations: must be a non-empty array of {name, controller, observer} or {name, fragment}");
  for (std::size_t i = 0; i < configs->size(); ++i) {
    const std::string path = "configurations." + std::to_string(i);
    const json& c = (*configs)[i];
    if (!c.is_object()) throw InputError(path + ": must be an object");
    Configuration cfg;
    ParamReader cr(c, path);
    cr("name", cfg.name);
    if (cfg.name.empty() || cfg.name.find_first_of(",\"\n/ ") != std::string::npos)
      fail_key(path, "name", "is required: a name without commas, quotes, slashes or spaces");
    for (const auto& other : s.configs)
      if (other.name == cfg.name) fail_key(path, "name", "duplicate configuration name \"" + cfg.name + "\"");
    cfg.sections = json::object();
    if (const json* frag = cr.find("fragment")) cfg.sections = load_maybe_path(*frag, base_dir, path + ".fragment");
    for (const char* sec : {"controller", "observer", "vessel", "model_error", "simulation", "metrics"})
      if (const json* v = cr.find(sec)) cfg.sections[sec] = *v;
    cr.finish();
    s.configs.push_back(cfg);
  }
  if (const json* st = rd.find("statistics")) {
    if (!st->is_object()) throw InputError("statistics: must be an object {\"bootstrap\": {...}}");
    ParamReader sr(*st, "statistics");
    if (const json* b = sr.find("bootstrap"))
      s.bootstrap = read_params<stats::BootstrapParams>(*b, "statistics.bootstrap", /*has_type_key=*/false);
    sr.finish();
  }
  if (const json* vars = rd.find("variables")) {
    if (!vars->is_array()) throw InputError("variables: must be an array");
    for (std::size_t i = 0; i < vars->size(); ++i)
      s.variables.push_back(parse_variable((*vars)[i], "variables." + std::to_string(i)));
  }
  rd.finish();
  // Every configuration must build with run 0's draws: bad input fails before any run.
  const RunDraw d0 = draw_run(s, 0);
  for (std::size_t c = 0; c < s.configs.size(); ++c) {
    try {
      build_scenario(configured_scenario(s, d0, c));
    } catch (const InputError& e) {
      throw InputError("configurations." + std::to_string(c) + " (" + s.configs[c].name + "): " + e.what());
    }
  }
  // The resolved sweep: base and fragments inlined, so that a run can be replayed from the output folder.
  s.source = j;
  s.source["base"] = s.base;
  s.source["runs"] = s.runs;
  s.source["seed"] = s.seed;
  json cs = json::array();
  for (const auto& c : s.configs) {
    json e = c.sections;
    e["name"] = c.name;
    cs.push_back(e);
  }
  s.source["configurations"] = cs;
  return s;
}

Sweep load_sweep(const std::string& path) {
  const json j = load_json_file(path);
  return sweep_from_json(j, fs::path(path).parent_path().string());
}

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
    d.values.push_back(shown);
  }
  d.scenario["simulation"]["seed"] = d.seed;
  return d;
}

json configured_scenario(const Sweep& s, const RunDraw& d, std::size_t config) {
  json j = d.scenario;
  const json& secs = s.configs.at(config).sections;
  for (auto it = secs.begin(); it != secs.end(); ++it) {
    if (it.key() == "simulation" || it.key() == "metrics") {
      for (auto kv = it->begin(); kv != it->end(); ++kv) j[it.key()][kv.key()] = kv.value();
    } else {
      j[it.key()] = it.value();
    }
  }
  return j;
}

}  // namespace usv
