// The optimiser core of `usvbench tune` (docs/tuning.md): NLopt over a box of
// bounded parameters, each mapped to [0, 1] (log10 for log scale), with the
// objective a plain std::function so that it can be tested without simulation.
// A run is one or two stages: the named algorithm on (a share of) the budget,
// then optionally a local polish from the best point found. Every random choice
// of NLopt is seeded by nlopt_srand(seed), so a run is reproducible.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace usv {

struct TuneParam {
  std::string key;   // dotted scenario key (or any label in tests)
  double low = 0, high = 1;
  bool log = false;  // log10 scale: low > 0
  double start = 0;  // physical start value, low <= start <= high
};

// Physical value <-> coordinate in [0, 1]; from_unit clamps to [low, high].
double to_unit(const TuneParam& p, double physical);
double from_unit(const TuneParam& p, double unit);

struct OptimizerSettings {
  std::string algorithm = "GN_CRS2_LM";  // any name of supported_algorithms()
  // Local polish from the best point after `algorithm`; "" for none. The tune
  // file's default is LN_BOBYQA after a global algorithm, none after a local one.
  std::string polish = "LN_BOBYQA";
  double polish_fraction = 0.4;            // share of the budget for the polish
  std::string local_algorithm = "LN_BOBYQA";  // the local optimiser of GN_MLSL_LDS
  long budget = 200;                       // evaluations (maxeval), all stages together
  double xtol_rel = 1e-6;                  // relative tolerance on the unit coordinates
  double ftol_rel = 1e-9;                  // relative tolerance on the objective
  double initial_step = 0.1;               // local algorithms, in unit coordinates
  int population = 0;                      // global population algorithms; 0 = NLopt's default
  std::uint64_t seed = 1;                  // nlopt_srand seed (stage s uses seed + s)
};

// The supported algorithm names, and the check of a name: InputError naming `key`
// and listing the valid names for anything else. Global names start with GN_.
const std::vector<std::string>& supported_algorithms();
std::string supported_algorithms_joined();
void check_algorithm(const std::string& name, const std::string& key);
bool is_global_algorithm(const std::string& name);

// The objective at a physical point; `phase` is the algorithm name of the stage.
using OptimizerObjective = std::function<double(const std::vector<double>& x, const std::string& phase)>;

struct OptimizeResult {
  std::vector<double> best;  // physical
  double best_value = 0;
  long evaluations = 0;
  bool stopped = false;      // should_stop() ended it early
  std::vector<std::string> stage_results;  // NLopt's return code per stage
};

// Minimises f over the box of `params`, starting at their start values, within
// settings.budget evaluations. should_stop() is asked after each evaluation; a
// true answer ends the run after that evaluation (nlopt_force_stop). An
// exception thrown by f stops NLopt and is rethrown.
OptimizeResult optimize(const std::vector<TuneParam>& params, const OptimizerSettings& settings,
                        const OptimizerObjective& f, const std::function<bool()>& should_stop = {});

}  // namespace usv
