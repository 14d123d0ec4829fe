// Reading the sections of a tune file (docs/tuning.md "The tune file"):
// scenarios or draws of the training and test sets, the objective and the
// optimiser settings; every error names its key.
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>

#include "experiments/sim/scenario.hpp"
#include "experiments/sweep/sweep.hpp"
#include "experiments/tune/spec_read.hpp"

namespace usv {
namespace tune_detail {

namespace fs = std::filesystem;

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

// A seed at `key`: 0 .. 2^64 - 1 as an integer or a string of digits (as --seed), or a whole float below 2^53.
std::uint64_t read_seed(ParamReader& r, const char* key, std::uint64_t def) {
  const json* v = r.find(key);
  if (!v) return def;
  const std::string what = join_path(r.path(), key);
  if (v->is_number_float()) {
    const double d = v->get<double>();
    if (!(d >= 0 && d <= 9007199254740992.0 && std::floor(d) == d))
      throw InputError(what + ": must be an integer in [0, 18446744073709551615] (got " + format_number(d) + ")");
    return static_cast<std::uint64_t>(d);
  }
  return seed_from_json(*v, what);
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
    const std::uint64_t seed = read_seed(r, "seed", 1);
    double n = read_number(r, "draws", true, 8);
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
    *sweep_seed = seed;
    sw.base = s.base;  // the sweep's variables over the tune's base and controller
    sw.seed = seed;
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


void read_objective(ParamReader& rd, TuneSpec& s) {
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
      // A subnormal scale (or a weight / scale that overflows) scores every draw infinite, i.e. at the cap.
      if (*t.scale < std::numeric_limits<double>::min() || !std::isfinite(t.weight / *t.scale))
        fail_key(path, "scale", "must be at least 2.2250738585072014e-308 and keep weight / scale finite (got scale " +
                                    format_number(*t.scale) + ", weight " + format_number(t.weight) +
                                    "): every draw would score the cap");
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
      // Every metric of analysis/metric_schema.hpp is >= 0: max <= 0 would be violated by every draw with a
      // non-zero value, with a penalty in the metric's own units (the violation is relative to |max|).
      if (!(c.max > 0))
        fail_key(path, "max", "must be > 0 (got " + format_number(c.max) + "): " + metric_name(c.metric) +
                                  " is never negative, so every draw would violate it");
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
  // A finished draw scores min(its terms and penalties, P). A term of weight w is w on average at the start
  // (normalised there); a weight so large that w * censored_score overflows scores every point at the cap.
  for (std::size_t i = 0; i < s.terms.size(); ++i)
    if (!std::isfinite(s.terms[i].weight * std::max(1.0, s.censored_score)))
      fail_key("objective.terms." + std::to_string(i), "weight",
               "is too large (" + format_number(s.terms[i].weight) + "): weight * max(1, censored_score) overflows, "
               "so every draw would score the cap objective.divergence_penalty = " + format_number(s.divergence_penalty));
  for (std::size_t i = 0; i < s.constraints.size(); ++i)
    if (!std::isfinite(s.constraints[i].weight * std::max(1.0, s.censored_score)))
      fail_key("objective.constraints." + std::to_string(i), "weight",
               "is too large (" + format_number(s.constraints[i].weight) + "): weight * max(1, censored_score) overflows");
}

void read_optimizer(ParamReader& rd, TuneSpec& s) {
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
    o.seed = read_seed(orr2, "seed", o.seed);
    orr2.finish();
  }
  // NLopt's population-based algorithms need more points than dimensions (CRS2
  // with population <= n reads past its arrays: a crash, not an error code).
  const std::size_t n = s.params.size();
  if (o.population > 0 && static_cast<std::size_t>(o.population) < n + 1)
    fail_key("optimizer", "population",
             "must be 0 (NLopt's default) or at least the number of tuned parameters + 1 = " + std::to_string(n + 1) +
                 " (got " + std::to_string(static_cast<long long>(o.population)) + ")");
  // Its (n + 1) x population doubles must fit in memory: at most 1e7 of them (80 MB).
  if (o.population > 0 && static_cast<double>(n + 1) * o.population > 1e7)
    fail_key("optimizer", "population",
             "must be at most 1e7 / (the number of tuned parameters + 1) = " +
                 std::to_string(static_cast<long long>(1e7 / static_cast<double>(n + 1))) + " (got " +
                 std::to_string(static_cast<long long>(o.population)) + ")");
  if (!polish_given) o.polish = is_global_algorithm(o.algorithm) ? "LN_BOBYQA" : "";
  // BOBYQA needs two or more variables; one parameter gets LN_SBPLX instead.
  if (s.params.size() < 2) {
    if (o.polish == "LN_BOBYQA") o.polish = "LN_SBPLX";
    if (o.algorithm == "LN_BOBYQA") o.algorithm = "LN_SBPLX";
    if (o.local_algorithm == "LN_BOBYQA") o.local_algorithm = "LN_SBPLX";
  }
}

}  // namespace tune_detail
}  // namespace usv
