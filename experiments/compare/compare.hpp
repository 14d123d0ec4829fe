// `usvbench compare`: the fair version of the paper's comparison
// (docs/tuning.md "Fair comparison"). Every controller tunes its own
// sliding-mode gains with the same objective, training draws and evaluation
// budget (the tune machinery, in DIR/<controller>/); every tuned controller then
// runs on the same held-out draws (the Monte Carlo machinery, DIR/heldout/,
// paired statistics against the first controller), and the paper's claims
// C1-C9 are re-evaluated with the tuned gains next to the printed/default ones.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "experiments/tune/tune.hpp"

namespace usv {

struct CompareController {
  std::string name;     // binn_ntsm, ntsm, smc, nftsm, ... (the claims use these names)
  std::string type;     // controller.type
  json fixed;           // controller keys fixed for this controller (not tuned; never k1, k2, D)
  json tune_source;     // the tune file this controller's tune is built from (objective scales filled later)
  TuneSpec tune;        // loaded from tune_source
};

struct CompareSpec {
  json base;                                  // resolved base scenario (`set` applied)
  std::vector<CompareController> controllers;  // the first is the reference of the paired statistics
  json objective;                             // the common objective section (as given)
  json test_sweep;                            // the held-out sweep (resolved, paths inlined)
  std::uint64_t test_seed = 1;
  long test_draws = 8;
  bool claims = true;                         // re-evaluate C1-C9
  std::optional<double> claims_t_final;       // shorter claim runs (tests); default: the paper's horizons
  std::string base_dir;                       // folder of the compare file
};

// Loads and checks a compare file; every error is an InputError naming its key.
// budget/seed override optimizer.budget/seed of every controller.
CompareSpec load_compare(const std::string& path, std::optional<long> budget = {},
                         std::optional<std::uint64_t> seed = {});
CompareSpec compare_from_json(const json& j, const std::string& base_dir, std::optional<long> budget = {},
                              std::optional<std::uint64_t> seed = {});

// The controller section of `c` on `scenario`: the scenario's virtual law
// (k1, k2, D, eq38_cross_gains) and, for binn_ntsm/ntsm on a binn_ntsm/ntsm
// scenario, its printed gains; then c.fixed.
json controller_section(const CompareController& c, const json& scenario);

struct CompareOptions {
  std::string out;
  int threads = 0;
  bool resume = false;
  bool figures = true;
  bool progress = false;
};

struct CompareControllerResult {
  std::string name;
  TuneResult tune;
  std::vector<std::string> keys;
};

struct CompareResult {
  std::vector<CompareControllerResult> controllers;
  bool complete = true;  // false: a tune stopped before its budget (a signal throws Interrupted instead)
  std::vector<std::string> changed_claims;  // claim ids whose verdict differs under the tuned gains
  double wall_seconds = 0;
};

CompareResult compare(CompareSpec spec, const CompareOptions& opt);

}  // namespace usv
