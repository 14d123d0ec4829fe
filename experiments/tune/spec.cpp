// Loading a tune file (docs/tuning.md "The tune file"): the base scenario and
// its overrides, the tuned parameters, and the resolved setup that fingerprints
// the journal; the other sections are read in spec_sections.cpp.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "experiments/sim/scenario.hpp"
#include "experiments/tune/spec_read.hpp"

namespace usv {

namespace fs = std::filesystem;
using namespace tune_detail;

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

namespace {

// Unit coordinates of no special value (not a simple fraction of the range).
constexpr double kAwkward[] = {0.1234567891, 0.7654321987};
constexpr int kGrid = 32;  // interior grid of a continuous range: from_unit(k / kGrid), 0 < k < kGrid

// Every combination of the discrete choices (one when there are none), with the continuous parameters at
// their start, their lows, their highs and (one at a time) at the awkward
// points, must give a valid scenario: rules between keys (p1 > q1 across two
// groups, ...) hold over the whole space before the first evaluation.
void check_space(const TuneSpec& s) {
  std::size_t combos = 1;
  for (const auto& d : s.discrete) combos = std::min<std::size_t>(combos * d.choices.size(), 1000000);
  const std::size_t np = s.params.size();
  std::vector<std::vector<double>> points;
  std::vector<double> x(np);
  for (double u : {-1.0, 0.0, 1.0}) {  // -1: every parameter at its start
    for (std::size_t i = 0; i < np; ++i) x[i] = u < 0 ? s.params[i].start : from_unit(s.params[i], u);
    points.push_back(x);
  }
  for (std::size_t i = 0; i < np; ++i)
    for (double u : kAwkward) {
      for (std::size_t k = 0; k < np; ++k) x[k] = s.params[k].start;
      x[i] = from_unit(s.params[i], u);
      points.push_back(x);
    }
  if (combos * points.size() > 20000) points.resize(1);  // many combinations: each at the start point
  if (combos > 20000) return;
  for (std::size_t c = 0; c < combos; ++c) {
    std::vector<double> full;
    std::string shown;
    std::size_t rest = c;
    std::vector<double> chosen;
    for (const auto& d : s.discrete) {
      const json& t = d.choices[rest % d.choices.size()];
      rest /= d.choices.size();
      for (std::size_t k = 0; k < d.keys.size(); ++k) {
        chosen.push_back(t[k].get<double>());
        shown += (shown.empty() ? "" : ", ") + d.keys[k] + " = " + format_number(chosen.back());
      }
    }
    for (const auto& pt : points) {
      full = pt;
      full.insert(full.end(), chosen.begin(), chosen.end());
      std::string at = shown;
      for (std::size_t i = 0; i < np; ++i) at += (at.empty() ? "" : ", ") + s.params[i].key + " = " + format_number(pt[i]);
      check_builds(candidate_scenario(s, s.base, full), "parameters (the combination " + at + ")");
    }
  }
}

}  // namespace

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
    // The bounds, the values next to them inside the range, the middle, two
    // points of no special value and a grid must give valid scenarios: an
    // integer key (p1) or a rule such as "t_final a whole multiple of dt" fails
    // inside a range whose bounds are valid, and a valid set such as "0 or at
    // least dt" (actuator_time_constant) fails right next to a valid bound.
    std::vector<double> probes = {p.low, p.high};
    for (double u : {0.5, kAwkward[0], kAwkward[1]}) probes.push_back(from_unit(p, u));
    probes.push_back(std::nextafter(p.low, p.high));
    probes.push_back(std::nextafter(p.high, p.low));
    for (int k = 1; k < kGrid; ++k) probes.push_back(from_unit(p, static_cast<double>(k) / kGrid));
    for (double v : probes) {
      json cand = s.base;
      json_set(cand, p.key, v, path);
      check_builds(cand, path + " (" + p.key + " = " + format_number(v) + ")" +
                             (v != p.low && v != p.high ? " inside the range; a key with only some valid values is "
                                                          "tuned with {keys, choice}"
                                                        : ""));
    }
    s.params.push_back(p);
  }
  check_space(s);

  read_objective(rd, s);

  // Training and test sets.
  std::string train_sweep, test_sweep;
  std::uint64_t train_seed = 0, test_seed = 0;
  const json* train = rd.find("train");
  s.train = read_draws(train, "train", s, base_dir, &train_sweep, &train_seed);
  if (s.train.empty()) s.train.push_back({"base", s.base});
  s.test = read_draws(rd.find("test"), "test", s, base_dir, &test_sweep, &test_seed);
  check_disjoint(s, !test_sweep.empty(), test_seed);

  read_optimizer(rd, s);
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