// Monte Carlo sweeps: a base scenario, named controller/observer
// configurations and random variables over dotted scenario keys. The seed of
// run i is a pure function of (master seed, i), and run i draws the same values
// for every configuration (common random numbers: differences are paired).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "analysis/statistics.hpp"
#include "core/params.hpp"

namespace usv {

struct RandomVariable {
  std::string key;           // dotted scenario path, e.g. initial.eta.0, model_error.m11, disturbance
  std::string distribution;  // uniform | normal | lognormal | choice
  double a = 0, b = 0;       // uniform: low, high; normal: mean, std; lognormal: mu, sigma of log
  json values;               // choice: the candidate values (any JSON, e.g. whole sections)
  std::vector<double> weights;  // choice: optional, default equal
  bool relative = false;     // value = base value * (1 + draw)
  // Applied only when every (key, value) here matches the drawn scenario, e.g.
  // {"disturbance.type": "wave_spectrum"} for a variable of one sea-state family.
  std::vector<std::pair<std::string, json>> only_if;
};

struct Configuration {
  std::string name;
  json sections;  // scenario sections replacing the base's (controller, observer, ...)
};

struct Sweep {
  json base;                         // the base scenario, resolved
  std::vector<Configuration> configs;
  std::vector<RandomVariable> variables;
  long runs = 100;
  std::uint64_t seed = 1;
  int keep = 0;                      // full trajectories for runs 0..keep-1
  // "statistics": {"bootstrap": {"resamples": 2000, "level": 0.95}}: the
  // bootstrap of the mean and of the mean paired difference (sweep_summary.hpp).
  stats::BootstrapParams bootstrap;
  json source;                       // the sweep as loaded, paths inlined: enough to repeat it
};

// Loads a sweep file; relative paths (base scenario, configuration fragments)
// are resolved against the sweep file's folder. Bad input throws InputError.
Sweep load_sweep(const std::string& path);
Sweep sweep_from_json(const json& j, const std::string& base_dir);

// The seed of run i: rng::derive_seed(master, "montecarlo-run", i), i.e. with
// SplitMix64's finaliser mix64, G = 0x9e3779b97f4a7c15, C = 0x632be59bd9b4e019
// and h = FNV-1a-64("montecarlo-run"):
//   run_seed = mix64(mix64(master + G) ^ mix64((h + i) G + C))   (mod 2^64).
std::uint64_t run_seed(std::uint64_t master, long run);

struct RunDraw {
  std::uint64_t seed = 0;
  std::vector<std::string> values;  // one per variable, as written to runs.csv ("" when not applied)
  json scenario;                    // base + draws, before a configuration is applied
  std::vector<std::pair<std::string, json>> assignments;  // the applied draws (key, value), in order
};

RunDraw draw_run(const Sweep& s, long run);
// base + the configuration's sections + the draws of run d (variables apply after
// the configuration, so a variable on controller.lambda1 reaches every
// configuration; sweep_from_json rejects variables a configuration also sets).
json configured_scenario(const Sweep& s, const RunDraw& d, std::size_t config);

}  // namespace usv
