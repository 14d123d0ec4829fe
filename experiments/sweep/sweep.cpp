#include "experiments/sweep/sweep.hpp"

#include "core/json_file.hpp"

#include <cmath>
#include <filesystem>

#include "core/random.hpp"
#include "experiments/sim/scenario.hpp"

namespace usv {

namespace fs = std::filesystem;

namespace {

// True if dotted path `a` equals `b` or one is a prefix of the other at a dot.
bool paths_overlap(const std::string& a, const std::string& b) {
  const std::string& s = a.size() <= b.size() ? a : b;
  const std::string& l = a.size() <= b.size() ? b : a;
  return l.compare(0, s.size(), s) == 0 && (l.size() == s.size() || l[s.size()] == '.');
}

// Every dotted path a configuration sets explicitly (leaves and whole arrays).
void explicit_paths(const json& j, const std::string& prefix, std::vector<std::string>& out) {
  if (j.is_object() && !j.empty()) {
    for (auto it = j.begin(); it != j.end(); ++it) explicit_paths(it.value(), join_path(prefix, it.key()), out);
  } else if (!prefix.empty()) {
    out.push_back(prefix);
  }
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
    double total = 0;
    for (double w : r.weights) {
      if (!(w >= 0) || !std::isfinite(w)) fail_key(path, "weights", "entries must be finite and >= 0");
      total += w;
    }
    if (!r.weights.empty() && !(total > 0))
      fail_key(path, "weights", "must have a positive sum (all weights are 0)");
    if (!std::isfinite(total))
      fail_key(path, "weights", "must have a finite sum (the sum " + format_number(r.weights[0]) +
                                    " + ... overflows); scale them down: only their ratios matter");
    if (r.relative) fail_key(path, "relative", "does not apply to choice");
  }
  if (const json* c = rd.find("only_if")) {
    if (!c->is_object()) fail_key(path, "only_if", "must be an object {dotted.key: value}");
    for (auto it = c->begin(); it != c->end(); ++it) r.only_if.emplace_back(it.key(), it.value());
  }
  rd.finish();
  return r;
}

// The base with a configuration's sections: simulation and metrics merge key by
// key, every other section is replaced.
json with_configuration(const json& base, const json& secs) {
  json j = base;
  for (auto it = secs.begin(); it != secs.end(); ++it) {
    if ((it.key() == "simulation" || it.key() == "metrics") && it->is_object()) {
      if (!j[it.key()].is_object()) j[it.key()] = json::object();
      for (auto kv = it->begin(); kv != it->end(); ++kv) j[it.key()][kv.key()] = kv.value();
    } else {
      j[it.key()] = it.value();
    }
  }
  return j;
}

// Variables are applied after the configuration's sections (so a variable on
// controller.lambda1 reaches every configuration's controller), and runs.csv
// records one value per (run, variable) for all configurations. Everything that
// would make a recorded value differ from the value a configuration used is
// rejected here, naming the variable.
void check_variables(const Sweep& s) {
  std::vector<std::vector<std::string>> config_paths;
  for (const auto& c : s.configs) {
    config_paths.emplace_back();
    explicit_paths(c.sections, "", config_paths.back());
  }
  for (std::size_t i = 0; i < s.variables.size(); ++i) {
    const RandomVariable& v = s.variables[i];
    const std::string path = "variables." + std::to_string(i);
    for (std::size_t k = 0; k < i; ++k)
      if (s.variables[k].key == v.key)
        throw InputError(path + ".key: " + v.key + " is already drawn by variables." + std::to_string(k) +
                         " (one variable per key)");
    for (std::size_t c = 0; c < s.configs.size(); ++c)
      for (const auto& p : config_paths[c])
        if (paths_overlap(p, v.key))
          throw InputError(path + ".key: " + v.key + " is also set by configuration \"" + s.configs[c].name +
                           "\" (" + p + "); the drawn value would replace it: remove one of the two");
    bool under_earlier = false;  // the key lies in a section an earlier variable draws
    for (std::size_t k = 0; k < i; ++k) under_earlier = under_earlier || paths_overlap(s.variables[k].key, v.key);
    if (v.relative && !under_earlier) {
      const json* base = json_at(s.base, v.key);
      for (std::size_t c = 0; c < s.configs.size(); ++c) {
        const json cj = with_configuration(s.base, s.configs[c].sections);
        const json* here = json_at(cj, v.key);
        if (!base || !here || *here != *base)
          throw InputError(path + ".key: relative draw on " + v.key + ", whose base value in configuration \"" +
                           s.configs[c].name + "\" (" + (here ? here->dump() : std::string("absent")) +
                           ") differs from the base scenario's (" + (base ? base->dump() : std::string("absent")) +
                           "); runs.csv could not record one value: give the key in the base scenario, or use an "
                           "absolute distribution");
      }
    }
    for (const auto& [ck, cv] : v.only_if) {
      bool known = json_at(s.base, ck) != nullptr;
      for (std::size_t k = 0; k < i && !known; ++k) known = paths_overlap(s.variables[k].key, ck);
      if (!known)
        throw InputError(path + ".only_if: " + ck + " is neither in the base scenario nor drawn by an earlier "
                                "variable, so the condition could never hold");
      for (std::size_t c = 0; c < s.configs.size(); ++c)
        for (const auto& p : config_paths[c])
          if (paths_overlap(p, ck))
            throw InputError(path + ".only_if: " + ck + " is set by configuration \"" + s.configs[c].name +
                             "\"; conditions test the base scenario and earlier draws only");
    }
  }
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
  // Bounded before the cast: a double beyond long's range would be undefined behaviour (found by fuzz_sweep).
  if (!(runs >= 1 && runs <= 1e9) || std::floor(runs) != runs)
    fail_key("", "runs", "must be an integer in [1, 1000000000] (got " + format_number(runs) + ")");
  s.runs = static_cast<long>(runs);
  if (const json* seed = rd.find("seed")) s.seed = seed_from_json(*seed, "seed");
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
    // The name becomes a folder (trajectories/run_i/NAME, replay/run_i/NAME) and a runs.csv field.
    if (!safe_path_name(cfg.name))
      fail_key(path, "name", "is required: 1 to 64 characters from A-Z a-z 0-9 _ . -, not \".\" or \"..\" (got \"" +
                                 cfg.name + "\")");
    for (const auto& other : s.configs)
      if (other.name == cfg.name) fail_key(path, "name", "duplicate configuration name \"" + cfg.name + "\"");
    cfg.sections = json::object();
    if (const json* frag = cr.find("fragment")) cfg.sections = load_maybe_path(*frag, base_dir, path + ".fragment");
    for (const char* sec :
         {"controller", "observer", "vessel", "model_error", "simulation", "metrics", "current", "sensors"})
      if (const json* v = cr.find(sec)) cfg.sections[sec] = *v;
    cr.finish();
    s.configs.push_back(cfg);
  }
  // The journal keeps one bit per task and a counter per 64 (experiments/montecarlo/journal.cpp), for the
  // whole sweep when it is finalised or merged (a shard holds only its own): 8e9 tasks, ~2 GB.
  if (static_cast<double>(s.runs) * static_cast<double>(s.configs.size()) > 8e9)
    fail_key("", "runs", "(or --runs) times the " + std::to_string(s.configs.size()) +
                             " configurations must be at most 8e9 tasks (got " + std::to_string(s.runs) + " runs)");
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
  check_variables(s);
  // Every configuration must build with run 0's draws: bad input fails before any run.
  const RunDraw d0 = draw_run(s, 0);
  for (std::size_t c = 0; c < s.configs.size(); ++c) {
    try {
      build_scenario(configured_scenario(s, d0, c));
    } catch (const InputError& e) {
      std::string hint;
      const std::string what = e.what();
      for (std::size_t i = 0; i < s.variables.size(); ++i)
        if (what.rfind(s.variables[i].key + ":", 0) == 0)
          hint = " (drawn by variables." + std::to_string(i) +
                 (what.find("unknown key") != std::string::npos
                      ? "; variables apply to every configuration, and this one has no such key)"
                      : ", in run 0)");
      throw InputError("configurations." + std::to_string(c) + " (" + s.configs[c].name + "): " + what + hint);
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

json configured_scenario(const Sweep& s, const RunDraw& d, std::size_t config) {
  json j = with_configuration(s.base, s.configs.at(config).sections);
  // The draws go on top of the configuration, so that they reach every configuration.
  for (const auto& [key, value] : d.assignments) json_set(j, key, value, "variable " + key);
  j["simulation"]["seed"] = d.seed;
  return j;
}

}  // namespace usv
