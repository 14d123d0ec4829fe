// Reading and checking a compare file (docs/tuning.md "Fair comparison"):
// every controller's tune is an ordinary tune file built from the common
// sections, so every key is checked by the tune machinery; errors name the
// key in the compare file (controllers.2.parameters.0.key, objective.terms.0...).
#include <cmath>
#include <filesystem>
#include <set>

#include "experiments/compare/compare.hpp"
#include "experiments/sim/scenario.hpp"
#include "experiments/sweep/sweep.hpp"
#include "experiments/tune/spec_read.hpp"

namespace usv {

namespace fs = std::filesystem;

namespace {

// The keys of the virtual law (eq. 8-11) that every controller shares: never tuned or fixed per controller.
const char* const kSharedKeys[] = {"k1", "k2", "D"};

bool ntsm_family(const std::string& t) { return t == "binn_ntsm" || t == "ntsm"; }

bool shared_key(const std::string& k) {
  for (const char* s : kSharedKeys)
    if (k == s) return true;
  return false;
}

void check_tuned_key(const json& key, const std::string& path, const char* field) {
  if (!key.is_string()) return;  // the tune reader names the type error
  const std::string k = key.get<std::string>();
  if (k.rfind("controller.", 0) != 0)
    fail_key(path, field, "\"" + k + "\": only controller gains (controller.*) are tuned in a comparison");
  const std::string tail = k.substr(11);
  if (tail == "type" || shared_key(tail))
    fail_key(path, field, "\"" + k + "\" belongs to the virtual law every controller shares (k1, k2, D): not tuned");
}

// The folders DIR/<name> of the controllers' tunes sit beside what compare itself
// writes: those names are refused (DIR/heldout/ holds the held-out sweep,
// DIR/figures/ the comparison's figures).
const char* const kReservedNames[] = {"heldout", "figures"};
constexpr std::size_t kMaxName = 64;

void check_name(const std::string& name, const std::string& path) {
  if (name.size() > kMaxName)
    fail_key(path, "name", "must be at most " + std::to_string(kMaxName) + " characters (got " +
                               std::to_string(name.size()) + ": \"" + name.substr(0, 40) + "...\")");
  if (name.empty() || name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_") !=
                          std::string::npos)
    fail_key(path, "name", "\"" + name + "\": letters, digits and _ only");
  for (const char* r : kReservedNames)
    if (name == r)
      fail_key(path, "name", "\"" + name + "\" is reserved: compare writes DIR/" + name + "/ itself (reserved: heldout, figures)");
}

// Rethrows a tune-file error with the compare file's key path.
[[noreturn]] void rethrow_for(const InputError& e, std::size_t i, const std::string& name) {
  const std::string m = e.what();
  const std::string p = "controllers." + std::to_string(i);
  if (m.rfind("parameters", 0) == 0) throw InputError(p + "." + m);
  if (m.rfind("base: ", 0) == 0) throw InputError(p + " (" + name + "): " + m.substr(6));
  throw InputError(m);
}

}  // namespace

json controller_section(const CompareController& c, const json& scenario) {
  const json* sc = json_at(scenario, "controller");
  json base_section = sc && sc->is_object() ? *sc : json::object();
  const std::string bt = base_section.value("type", std::string("binn_ntsm"));
  json out;
  if (ntsm_family(bt) && ntsm_family(c.type)) {  // the printed gains (as `usvbench reproduce`)
    out = base_section;
    out["type"] = c.type;
    if (c.type == "ntsm") out["derivatives"] = "exact";
  } else {
    out = {{"type", c.type}};
    for (const char* k : {"k1", "k2", "D", "eq38_cross_gains"})
      if (base_section.contains(k)) out[k] = base_section[k];
  }
  for (auto it = c.fixed.begin(); it != c.fixed.end(); ++it) out[it.key()] = it.value();
  return out;
}

CompareSpec compare_from_json(const json& j, const std::string& base_dir, std::optional<long> budget,
                              std::optional<std::uint64_t> seed) {
  if (!j.is_object()) throw InputError("compare: must be a JSON object");
  CompareSpec s;
  s.base_dir = base_dir;
  ParamReader rd(j, "");
  rd.accept("description");

  const json* base = rd.find("base");
  if (!base) throw InputError("base: is required (a scenario object or a path to a scenario file)");
  json b = tune_detail::load_maybe_path(*base, base_dir, "base");
  if (!b.is_object()) throw InputError("base: must be a scenario object");
  if (const json* set = rd.find("set")) {
    if (!set->is_object()) fail_key("", "set", "must be an object {dotted.key: value}");
    for (auto it = set->begin(); it != set->end(); ++it) json_set(b, it.key(), it.value(), "set");
  }
  try {
    s.base = build_scenario(b).resolved();
  } catch (const InputError& e) {
    throw InputError(std::string("base: ") + e.what());
  }

  const json* objective = rd.find("objective");
  if (!objective) throw InputError("objective: is required: {terms: [{metric, weight}], constraints, ...}");
  s.objective = *objective;
  const json* train = rd.find("train");
  const json* test = rd.find("test");
  if (!test || !test->is_object() || !test->contains("sweep"))
    throw InputError("test: is required: the held-out draws {sweep, seed, draws} (a sweep file or inline sweep)");
  json optimizer = json::object();
  if (const json* o = rd.find("optimizer")) {
    if (!o->is_object()) fail_key("", "optimizer", "must be an object");
    optimizer = *o;
  }
  if (budget) optimizer["budget"] = *budget;
  if (seed) optimizer["seed"] = *seed;

  // The held-out sweep: its variables over the compare's base.
  {
    ParamReader tr(*test, "test");
    const json& sw = (*test)["sweep"];
    tr.accept("sweep");
    const std::uint64_t sd = tune_detail::read_seed(tr, "seed", 1);
    const double n = tune_detail::read_number(tr, "draws", true, 8);
    tr.finish();
    if (!(n >= 1) || std::floor(n) != n || n > 1e6) fail_key("test", "draws", "must be a positive integer");
    s.test_seed = sd;
    s.test_draws = static_cast<long>(n);
    try {
      const Sweep loaded = sw.is_string() ? load_sweep((fs::path(sw.get<std::string>()).is_relative()
                                                           ? fs::path(base_dir) / sw.get<std::string>()
                                                           : fs::path(sw.get<std::string>()))
                                                          .string())
                                          : sweep_from_json(sw, base_dir);
      s.test_sweep = loaded.source;
    } catch (const InputError& e) {
      throw InputError(std::string("test.sweep: ") + e.what());
    }
  }

  if (const json* cl = rd.find("claims")) {
    if (!cl->is_object()) fail_key("", "claims", "must be an object {enabled, t_final}");
    ParamReader cr(*cl, "claims");
    cr("enabled", s.claims);
    if (const json* tf = cr.find("t_final"); tf && !tf->is_null()) {
      if (!tf->is_number()) fail_key("claims", "t_final", "must be a number of seconds or null");
      s.claims_t_final = tf->get<double>();
      require_positive("claims", "t_final", *s.claims_t_final);
    }
    cr.finish();
  }

  const json* cs = rd.find("controllers");
  if (!cs || !cs->is_array() || cs->empty())
    throw InputError("controllers: must be a non-empty array of {name, type, controller, parameters}");
  std::set<std::string> names;
  for (std::size_t i = 0; i < cs->size(); ++i) {
    const std::string path = "controllers." + std::to_string(i);
    const json& e = (*cs)[i];
    if (!e.is_object()) throw InputError(path + ": must be an object {name, type, controller, parameters}");
    ParamReader cr(e, path);
    CompareController c;
    cr("type", c.type);
    if (c.type.empty()) fail_key(path, "type", "is required (a controller type: binn_ntsm, ntsm, smc, nftsm)");
    c.name = c.type;
    cr("name", c.name);
    check_name(c.name, path);
    if (!names.insert(c.name).second) fail_key(path, "name", "duplicate controller name \"" + c.name + "\"");
    // The claims C1-C9 read the controllers by these names as the paper's laws.
    for (const char* claim_name : {"binn_ntsm", "ntsm", "smc", "nftsm"})
      if (c.name == claim_name && c.type != claim_name)
        fail_key(path, "name", "\"" + c.name + "\" is the name the claims read as the paper's " + c.name +
                                   ": a controller of type \"" + c.type + "\" may not take it");
    c.fixed = json::object();
    if (const json* f = cr.find("controller")) {
      if (!f->is_object()) fail_key(path, "controller", "must be an object of fixed controller keys");
      for (auto it = f->begin(); it != f->end(); ++it) {
        if (it.key() == "type") fail_key(path + ".controller", "type", "give the type as " + path + ".type");
        if (shared_key(it.key()))
          fail_key(path + ".controller", it.key().c_str(),
                   "belongs to the virtual law every controller shares (set it in the base scenario)");
      }
      c.fixed = *f;
    }
    const json* params = cr.find("parameters");
    if (!params || !params->is_array() || params->empty())
      fail_key(path, "parameters", "must be a non-empty array of tune parameters (docs/tuning.md)");
    for (std::size_t k = 0; k < params->size(); ++k) {
      const json& p = (*params)[k];
      const std::string pp = path + ".parameters." + std::to_string(k);
      if (!p.is_object()) continue;  // named by the tune reader
      if (p.contains("key")) check_tuned_key(p["key"], pp, "key");
      if (p.contains("keys") && p["keys"].is_array())
        for (const auto& key : p["keys"]) check_tuned_key(key, pp, "keys");
    }
    cr.finish();
    json tj = {{"base", s.base}, {"controller", controller_section(c, s.base)}, {"parameters", *params},
               {"objective", s.objective}, {"test", *test}, {"optimizer", optimizer}};
    if (train) tj["train"] = *train;
    c.tune_source = tj;
    try {
      c.tune = tune_from_json(tj, base_dir);
    } catch (const InputError& e) {
      rethrow_for(e, i, c.name);
    }
    s.controllers.push_back(std::move(c));
  }
  rd.finish();
  return s;
}

CompareSpec load_compare(const std::string& path, std::optional<long> budget, std::optional<std::uint64_t> seed) {
  return compare_from_json(load_json_file(path), fs::path(path).parent_path().string(), budget, seed);
}

}  // namespace usv
