// Reading and checking a tune file (docs/tuning.md); every error names its key.
#include <cmath>
#include <filesystem>
#include <set>

#include "experiments/scenario.hpp"
#include "experiments/sweep.hpp"
#include "experiments/tune.hpp"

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

// Builds `scenario`; an InputError gets `what` in front.
void check_builds(const json& scenario, const std::string& what) {
  try {
    build_scenario(scenario);
  } catch (const InputError& e) {
    throw InputError(what + ": " + e.what());
  }
}

double read_number(ParamReader& r, const char* key, bool required, double def) {
  const json* v = r.find(key);
  if (!v) {
    if (required) fail_key(r.path(), key, "is required");
    return def;
  }
  if (!v->is_number()) fail_key(r.path(), key, std::string("must be a number, not ") + v->type_name());
  const double d = v->get<double>();
  require_finite(r.path(), key, d);
  return d;
}

// The numeric base value at a dotted key, or an InputError naming `path.field`.
double base_number(const json& base, const std::string& key, const std::string& path, const char* field) {
  const json* v = json_at(base, key);
  if (!v) fail_key(path, field, "\"" + key + "\" does not exist in the base scenario (see `usvbench defaults`)");
  if (!v->is_number())
    fail_key(path, field, "\"" + key + "\" is not numeric in the base scenario (it is " + v->type_name() + ")");
  return v->get<double>();
}

Metric read_metric(ParamReader& r) {
  std::string name;
  r("metric", name);
  if (name.empty()) fail_key(r.path(), "metric", "is required (valid: " + metric_names_joined() + ")");
  const auto m = metric_from_name(name);
  if (!m) fail_key(r.path(), "metric", "unknown metric \"" + name + "\" (valid: " + metric_names_joined() + ")");
  if (!metric_def(*m).deterministic)
    fail_key(r.path(), "metric", "\"" + name + "\" is not a deterministic metric and cannot be optimised");
  return *m;
}

std::vector<TuneDraw> read_draws(const json* j, const std::string& path, const TuneSpec& s,
                                 const std::string& base_dir, std::string* sweep_id, std::uint64_t* sweep_seed) {
  std::vector<TuneDraw> draws;
  if (!j) return draws;
  if (!j->is_object()) throw InputError(path + ": must be an object {scenarios: [...]} or {sweep, seed, draws}");
  ParamReader r(*j, path);
  const json* scen = r.find("scenarios");
  const json* sweep = r.find("sweep");
  if (scen && sweep) fail_key(path, "sweep", "give either scenarios or sweep, not both");
  if (scen) {
    if (!scen->is_array() || scen->empty()) fail_key(path, "scenarios", "must be a non-empty array of {label, set}");
    for (std::size_t i = 0; i < scen->size(); ++i) {
      const std::string p = path + ".scenarios." + std::to_string(i);
      const json& e = (*scen)[i];
      if (!e.is_object()) throw InputError(p + ": must be an object {label, set: {dotted.key: value}}");
      ParamReader er(e, p);
      TuneDraw d;
      d.label = "scenario " + std::to_string(i);
      er("label", d.label);
      d.scenario = s.base;
      if (const json* set = er.find("set")) {
        if (!set->is_object()) fail_key(p, "set", "must be an object {dotted.key: value}");
        for (auto it = set->begin(); it != set->end(); ++it) {
          if (!json_at(s.base, it.key()))
            fail_key(p + ".set", it.key().c_str(), "does not exist in the base scenario (see `usvbench defaults`)");
          json_set(d.scenario, it.key(), it.value(), p + ".set");
        }
      }
      er.finish();
      check_builds(d.scenario, p);
      draws.push_back(std::move(d));
    }
  } else if (sweep) {
    double seed = 1, n = 8;
    seed = read_number(r, "seed", false, seed);
    n = read_number(r, "draws", true, n);
    if (!(seed >= 0) || std::floor(seed) != seed || seed > 9e15) fail_key(path, "seed", "must be a non-negative integer");
    if (!(n >= 1) || std::floor(n) != n || n > 1e6) fail_key(path, "draws", "must be a positive integer");
    Sweep sw;
    try {
      sw = sweep->is_string() ? load_sweep((fs::path(sweep->get<std::string>()).is_relative()
                                                ? fs::path(base_dir) / sweep->get<std::string>()
                                                : fs::path(sweep->get<std::string>()))
                                               .string())
                              : sweep_from_json(*sweep, base_dir);
    } catch (const InputError& e) {
      throw InputError(path + ".sweep: " + e.what());
    }
    *sweep_id = sweep->dump();
    *sweep_seed = static_cast<std::uint64_t>(seed);
    sw.base = s.base;  // the sweep's variables over the tune's base and controller
    sw.seed = static_cast<std::uint64_t>(seed);
    for (long i = 0; i < static_cast<long>(n); ++i) {
      TuneDraw d;
      RunDraw rd;
      try {
        rd = draw_run(sw, i);
      } catch (const InputError& e) {
        throw InputError(path + ".sweep: " + e.what());
      }
      d.label = "draw " + std::to_string(i) + " (seed " + std::to_string(rd.seed) + ")";
      d.scenario = std::move(rd.scenario);
      check_builds(d.scenario, path + ": draw " + std::to_string(i));
      draws.push_back(std::move(d));
    }
  } else {
    throw InputError(path + ": give scenarios: [...] or sweep, seed, draws");
  }
  r.finish();
  return draws;
}

}  // namespace

std::vector<std::string> tuned_keys(const TuneSpec& s) {
  std::vector<std::string> k;
  for (const auto& p : s.params) k.push_back(p.key);
  for (const auto& d : s.discrete) k.insert(k.end(), d.keys.begin(), d.keys.end());
  return k;
}

json candidate_scenario(const TuneSpec& s, const json& draw, const std::vector<double>& x) {
  json c = draw;
  std::size_t i = 0;
  for (const auto& p : s.params) json_set(c, p.key, x.at(i++), "tune");
  for (const auto& d : s.discrete)
    for (const auto& k : d.keys) {
      const double v = x.at(i++);
      // integers stay integers (p, q are integer keys)
      if (std::floor(v) == v && std::fabs(v) < 9e15) json_set(c, k, static_cast<long long>(v), "tune");
      else json_set(c, k, v, "tune");
    }
  return c;
}

TuneSpec tune_from_json(const json& j, const std::string& base_dir, const std::vector<std::string>& sets) {
  if (!j.is_object()) throw InputError("tune: must be a JSON object");
  TuneSpec s;
  ParamReader rd(j, "");
  rd.accept("description");

  // Base scenario, controller, overrides.
  const json* base = rd.find("base");
  if (!base) throw InputError("base: is required (a scenario object or a path to a scenario file)");
  json b = load_maybe_path(*base, base_dir, "base");
  if (!b.is_object()) throw InputError("base: must be a scenario object");
  if (const json* c = rd.find("controller")) {
    if (!c->is_object()) fail_key("", "controller", "must be an object (a controller section)");
    const json* bt = json_at(b, "controller.type");
    const auto ct = c->find("type");
    if (ct != c->end() && (!bt || *bt != *ct)) {
      b["controller"] = *c;  // another controller type: its own defaults
    } else {
      if (!b.contains("controller") || !b["controller"].is_object()) b["controller"] = json::object();
      for (auto it = c->begin(); it != c->end(); ++it) b["controller"][it.key()] = it.value();
    }
  }
  if (const json* set = rd.find("set")) {
    if (!set->is_object()) fail_key("", "set", "must be an object {dotted.key: value}");
    for (auto it = set->begin(); it != set->end(); ++it) json_set(b, it.key(), it.value(), "set");
  }
  apply_overrides(b, sets);
  try {
    s.base = build_scenario(b).resolved();
  } catch (const InputError& e) {
    throw InputError(std::string("base: ") + e.what());
  }

  // Parameters.
  const json* params = rd.find("parameters");
  if (!params || !params->is_array() || params->empty())
    throw InputError("parameters: must be a non-empty array of {key, low, high, scale, start} or {keys, choice}");
  std::set<std::string> seen;
  for (std::size_t i = 0; i < params->size(); ++i) {
    const std::string path = "parameters." + std::to_string(i);
    const json& e = (*params)[i];
    if (!e.is_object()) throw InputError(path + ": must be an object");
    ParamReader pr(e, path);
    if (e.contains("choice") || e.contains("keys")) {
      DiscreteParam d;
      const json* keys = pr.find("keys");
      if (!keys || !keys->is_array() || keys->empty())
        fail_key(path, "keys", "must be a non-empty array of dotted keys, e.g. [\"controller.p1\", \"controller.q1\"]");
      for (const auto& k : *keys) {
        if (!k.is_string()) fail_key(path, "keys", "entries must be strings");
        const std::string key = k.get<std::string>();
        base_number(s.base, key, path, "keys");
        if (!seen.insert(key).second) fail_key(path, "keys", "\"" + key + "\" is tuned twice");
        d.keys.push_back(key);
      }
      const json* choice = pr.find("choice");
      if (!choice || !choice->is_array() || choice->empty())
        fail_key(path, "choice", "must be a non-empty array of value tuples, e.g. [[5, 3], [7, 5]]");
      for (std::size_t c = 0; c < choice->size(); ++c) {
        const std::string cp = path + ".choice." + std::to_string(c);
        const json& t = (*choice)[c];
        if (!t.is_array() || t.size() != d.keys.size())
          throw InputError(cp + ": must be an array of " + std::to_string(d.keys.size()) + " numbers (one per key)");
        json cand = s.base;
        for (std::size_t k = 0; k < t.size(); ++k) {
          if (!t[k].is_number()) throw InputError(cp + ": entries must be numbers");
          json_set(cand, d.keys[k], t[k], cp);
        }
        check_builds(cand, cp);  // p, q odd with p > q etc.
        d.choices.push_back(t);
      }
      pr.finish();
      s.discrete.push_back(std::move(d));
      continue;
    }
    TuneParam p;
    pr("key", p.key);
    if (p.key.empty()) fail_key(path, "key", "is required (a dotted scenario key, e.g. controller.lambda1)");
    const double base_value = base_number(s.base, p.key, path, "key");
    if (!seen.insert(p.key).second) fail_key(path, "key", "\"" + p.key + "\" is tuned twice");
    p.low = read_number(pr, "low", true, 0);
    p.high = read_number(pr, "high", true, 0);
    std::string scale = "linear";
    pr("scale", scale);
    require_one_of(path, "scale", scale, {"linear", "log"});
    p.log = scale == "log";
    if (!(p.low < p.high))
      fail_key(path, "high", "must be > low (got low " + format_number(p.low) + ", high " + format_number(p.high) + ")");
    if (p.log && !(p.low > 0)) fail_key(path, "low", "must be > 0 for scale log (got " + format_number(p.low) + ")");
    const bool has_start = e.contains("start");
    p.start = read_number(pr, "start", false, base_value);
    if (!(p.start >= p.low && p.start <= p.high))
      fail_key(path, "start",
               std::string(has_start ? "" : "(default: the base scenario's value) ") + format_number(p.start) +
                   " is outside [" + format_number(p.low) + ", " + format_number(p.high) + "]");
    pr.finish();
    // The bounds and the middle of the box must give valid scenarios (catches integer or positive keys).
    for (double v : {p.low, p.high, from_unit(p, 0.5)}) {
      json cand = s.base;
      json_set(cand, p.key, v, path);
      check_builds(cand, path + " (" + p.key + " = " + format_number(v) + ")");
    }
    s.params.push_back(p);
  }

  // Objective and constraints.
  const json* obj = rd.find("objective");
  if (!obj || !obj->is_object())
    throw InputError("objective: is required: {terms: [{metric, weight}], constraints, divergence_penalty, censored_score}");
  ParamReader orr(*obj, "objective");
  const json* terms = orr.find("terms");
  if (!terms || !terms->is_array() || terms->empty())
    fail_key("objective", "terms", "must be a non-empty array of {metric, weight, scale}");
  std::set<int> seen_metric;
  for (std::size_t i = 0; i < terms->size(); ++i) {
    const std::string path = "objective.terms." + std::to_string(i);
    if (!(*terms)[i].is_object()) throw InputError(path + ": must be an object {metric, weight, scale}");
    ParamReader tr((*terms)[i], path);
    ObjectiveTerm t;
    t.metric = read_metric(tr);
    if (!seen_metric.insert(static_cast<int>(t.metric)).second)
      fail_key(path, "metric", std::string("\"") + metric_name(t.metric) + "\" appears twice");
    t.weight = read_number(tr, "weight", false, 1.0);
    require_nonnegative(path, "weight", t.weight);
    if (const json* sc = tr.find("scale"); sc && !sc->is_null()) {
      if (!sc->is_number()) fail_key(path, "scale", "must be a number or null");
      t.scale = sc->get<double>();
      require_positive(path, "scale", *t.scale);
    }
    tr.finish();
    s.terms.push_back(t);
  }
  if (const json* cons = orr.find("constraints")) {
    if (!cons->is_array()) fail_key("objective", "constraints", "must be an array of {metric, max, weight}");
    for (std::size_t i = 0; i < cons->size(); ++i) {
      const std::string path = "objective.constraints." + std::to_string(i);
      if (!(*cons)[i].is_object()) throw InputError(path + ": must be an object {metric, max, weight}");
      ParamReader cr((*cons)[i], path);
      MetricConstraint c;
      c.metric = read_metric(cr);
      c.max = read_number(cr, "max", true, 0);
      c.weight = read_number(cr, "weight", false, c.weight);
      require_nonnegative(path, "weight", c.weight);
      cr.finish();
      s.constraints.push_back(c);
    }
  }
  s.divergence_penalty = read_number(orr, "divergence_penalty", false, s.divergence_penalty);
  require_positive("objective", "divergence_penalty", s.divergence_penalty);
  s.censored_score = read_number(orr, "censored_score", false, s.censored_score);
  require_nonnegative("objective", "censored_score", s.censored_score);
  orr.finish();

  // Training and test sets.
  std::string train_sweep, test_sweep;
  std::uint64_t train_seed = 0, test_seed = 0;
  const json* train = rd.find("train");
  s.train = read_draws(train, "train", s, base_dir, &train_sweep, &train_seed);
  if (s.train.empty()) s.train.push_back({"base", s.base});
  s.test = read_draws(rd.find("test"), "test", s, base_dir, &test_sweep, &test_seed);
  if (!train_sweep.empty() && train_sweep == test_sweep && train_seed == test_seed)
    fail_key("test", "seed", "must differ from train.seed: the test draws would be the training draws");

  // Optimiser.
  OptimizerSettings& o = s.optimizer;
  bool polish_given = false;
  if (const json* oj = rd.find("optimizer")) {
    if (!oj->is_object()) fail_key("", "optimizer", "must be an object");
    ParamReader orr2(*oj, "optimizer");
    orr2("algorithm", o.algorithm);
    check_algorithm(o.algorithm, "optimizer.algorithm");
    if (const json* pj = orr2.find("polish")) {
      polish_given = true;
      if (pj->is_null()) o.polish.clear();
      else if (!pj->is_string()) fail_key("optimizer", "polish", "must be an algorithm name, \"none\" or null");
      else o.polish = pj->get<std::string>() == "none" ? "" : pj->get<std::string>();
      if (!o.polish.empty()) {
        check_algorithm(o.polish, "optimizer.polish");
        if (is_global_algorithm(o.polish)) fail_key("optimizer", "polish", "must be a local algorithm (LN_...)");
      }
    }
    o.polish_fraction = read_number(orr2, "polish_fraction", false, o.polish_fraction);
    if (!(o.polish_fraction >= 0 && o.polish_fraction < 1)) fail_key("optimizer", "polish_fraction", "must be in [0, 1)");
    orr2("local_algorithm", o.local_algorithm);
    check_algorithm(o.local_algorithm, "optimizer.local_algorithm");
    if (is_global_algorithm(o.local_algorithm))
      fail_key("optimizer", "local_algorithm", "must be a local algorithm (LN_...)");
    const double budget = read_number(orr2, "budget", false, static_cast<double>(o.budget));
    if (!(budget >= 1) || std::floor(budget) != budget || budget > 1e9)
      fail_key("optimizer", "budget", "must be a positive integer (got " + format_number(budget) + ")");
    o.budget = static_cast<long>(budget);
    o.xtol_rel = read_number(orr2, "xtol_rel", false, o.xtol_rel);
    require_nonnegative("optimizer", "xtol_rel", o.xtol_rel);
    o.ftol_rel = read_number(orr2, "ftol_rel", false, o.ftol_rel);
    require_nonnegative("optimizer", "ftol_rel", o.ftol_rel);
    o.initial_step = read_number(orr2, "initial_step", false, o.initial_step);
    if (!(o.initial_step > 0 && o.initial_step <= 1)) fail_key("optimizer", "initial_step", "must be in (0, 1]");
    orr2("population", o.population);
    require_nonnegative("optimizer", "population", o.population);
    const double seed = read_number(orr2, "seed", false, static_cast<double>(o.seed));
    if (!(seed >= 0) || std::floor(seed) != seed || seed > 9e15) fail_key("optimizer", "seed", "must be a non-negative integer");
    o.seed = static_cast<std::uint64_t>(seed);
    orr2.finish();
  }
  if (!polish_given) o.polish = is_global_algorithm(o.algorithm) ? "LN_BOBYQA" : "";
  // BOBYQA needs two or more variables; one parameter gets LN_SBPLX instead.
  if (s.params.size() < 2) {
    if (o.polish == "LN_BOBYQA") o.polish = "LN_SBPLX";
    if (o.algorithm == "LN_BOBYQA") o.algorithm = "LN_SBPLX";
    if (o.local_algorithm == "LN_BOBYQA") o.local_algorithm = "LN_SBPLX";
  }
  rd.finish();

  // The resolved setup: everything an evaluation depends on.
  json src = json::object();
  src["base"] = s.base;
  json ps = json::array();
  for (const auto& p : s.params)
    ps.push_back({{"key", p.key}, {"low", p.low}, {"high", p.high}, {"scale", p.log ? "log" : "linear"}, {"start", p.start}});
  for (const auto& d : s.discrete) ps.push_back({{"keys", d.keys}, {"choice", d.choices}});
  src["parameters"] = ps;
  json ts = json::array();
  for (const auto& t : s.terms)
    ts.push_back({{"metric", metric_name(t.metric)}, {"weight", t.weight}, {"scale", t.scale ? json(*t.scale) : json()}});
  json cs = json::array();
  for (const auto& c : s.constraints) cs.push_back({{"metric", metric_name(c.metric)}, {"max", c.max}, {"weight", c.weight}});
  src["objective"] = {{"terms", ts}, {"constraints", cs}, {"divergence_penalty", s.divergence_penalty},
                      {"censored_score", s.censored_score}};
  json tr = json::array(), te = json::array();
  for (const auto& d : s.train) tr.push_back({{"label", d.label}, {"scenario", d.scenario}});
  for (const auto& d : s.test) te.push_back({{"label", d.label}, {"scenario", d.scenario}});
  src["train"] = tr;
  src["test"] = te;
  s.source = src;
  return s;
}

TuneSpec load_tune(const std::string& path, const std::vector<std::string>& sets) {
  const json j = load_json_file(path);
  return tune_from_json(j, fs::path(path).parent_path().string(), sets);
}

}  // namespace usv
