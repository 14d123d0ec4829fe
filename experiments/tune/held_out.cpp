// The held-out check of a tune file: no test draw may run what a training draw
// runs. A draw is compared as the run it makes: the resolved scenario (every
// default filled in, numbers and seeds in one spelling: 5 and "5" are one
// seed), without the keys that cannot change the run: description, and every
// tuned key, which the tuner overwrites with the candidate's value. So the same
// sweep spelled as another path, an inline copy or a copied file with the same
// seed is caught, and so is a test set that differs from training only in its
// description or in a tuned key's value, and any partial overlap. Different
// seeds give different run seeds (run_seed is a hash of seed and index).
#include <unordered_map>

#include "experiments/sim/scenario.hpp"
#include "experiments/tune/spec_read.hpp"

namespace usv {
namespace tune_detail {

namespace {

// A hash consistent with json's ==, which compares numbers by value (5 == 5.0).
std::size_t value_hash(const json& j) {
  std::size_t h = j.is_number() ? 7 : static_cast<std::size_t>(j.type()) + 11;  // every number one kind
  auto mix = [&h](std::size_t v) { h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2); };
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      mix(std::hash<std::string>()(it.key()));
      mix(value_hash(it.value()));
    }
  } else if (j.is_array()) {
    for (const auto& e : j) mix(value_hash(e));
  } else if (j.is_number()) {
    mix(std::hash<double>()(j.get<double>()));
  } else if (j.is_string()) {
    mix(std::hash<std::string>()(j.get<std::string>()));
  } else if (j.is_boolean()) {
    mix(j.get<bool>() ? 1 : 2);
  }
  return h;
}

}  // namespace

json run_identity(const TuneSpec& s, const json& scenario) {
  json r = build_scenario(scenario).resolved();
  r.erase("description");
  for (const auto& k : tuned_keys(s)) json_set(r, k, nullptr, "tune");
  return r;
}

void check_disjoint(const TuneSpec& s, bool test_is_sweep, std::uint64_t test_seed) {
  std::vector<json> train;
  train.reserve(s.train.size());
  std::unordered_multimap<std::size_t, std::size_t> by_hash;
  for (std::size_t i = 0; i < s.train.size(); ++i) {
    train.push_back(run_identity(s, s.train[i].scenario));
    by_hash.emplace(value_hash(train.back()), i);
  }
  for (std::size_t k = 0; k < s.test.size(); ++k) {
    const json test = run_identity(s, s.test[k].scenario);
    const auto range = by_hash.equal_range(value_hash(test));
    for (auto it = range.first; it != range.second; ++it) {
      if (train[it->second] != test) continue;
      const std::string same = "test " + s.test[k].label + " runs what training " + s.train[it->second].label +
                               " runs; description and the tuned keys do not change a run";
      if (test_is_sweep)
        fail_key("test", "seed",
                 std::to_string(test_seed) + " with these sweep variables gives the training draws (" + same +
                     "): the held-out objective would repeat the training one; give another test.seed or sweep");
      fail_key("test.scenarios." + std::to_string(k), "set",
               "gives the scenario of the training set (" + same + "): the held-out objective would repeat it");
    }
  }
}

}  // namespace tune_detail
}  // namespace usv
