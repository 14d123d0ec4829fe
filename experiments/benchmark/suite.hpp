// The suite file of `usvbench benchmark` (docs/benchmark.md): tasks (a base
// scenario with its overrides, a horizon, a weight and sweep-style random
// variables that define its draws), controllers with their tunable gains, one
// objective, the optimiser, the statistics and the profiles that size a run.
// Every key is checked like a scenario key; every error is an InputError
// naming the key.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "experiments/sweep/sweep.hpp"
#include "experiments/tune/tune.hpp"

namespace usv {

// The sizes a profile sets (docs/benchmark.md "Profiles").
struct SuiteProfile {
  long budget = 40;         // optimiser evaluations per controller and tuning seed (the start on top)
  long tuning_seeds = 3;    // K independent tuning seeds
  long train_draws = 3;     // training draws per task
  long heldout = 128;       // held-out draws per task
  double horizon_scale = 1; // every task's horizon times this (rounded to its dt grid)
};

// The most draws (training + held-out, over all tasks) one suite holds: every
// draw keeps its resolved scenario in memory (about 15 KB each).
constexpr long kMaxSuiteDraws = 1000000;

struct SuiteTask {
  std::string name;
  double weight = 1;
  json scenario;                    // resolved base: `set` and the horizon applied
  Sweep sweep;                      // the task's variables over `scenario` (one configuration)
  std::vector<RunDraw> train, heldout;  // the resolved draws (profile sizes)
};

struct SuiteController {
  std::string name, type;
  json fixed;                   // controller keys fixed for this controller
  std::vector<TuneSpec> tune;   // per task: parameters checked on that task's scenario
};

struct Suite {
  std::string proposed;                       // controllers[0].name
  std::vector<SuiteTask> tasks;
  std::vector<SuiteController> controllers;   // the proposed controller first
  OptimizerSettings optimizer;                // budget and seed are set per tuning seed
  double alpha = 0.05;
  std::uint64_t seed = 1;                     // draws of every task; tuning seed k is seed + k
  std::string profile_name;
  SuiteProfile profile;                       // the chosen profile with the CLI overrides
  json source;                                // the suite as loaded, paths inlined (fingerprints)
};

struct SuiteOverrides {
  std::string profile = "quick";
  std::optional<long> budget, tuning_seeds, heldout;
  std::optional<std::uint64_t> seed;
};

// Loads and checks a suite file and resolves the draws of the chosen profile.
// The draws are checked as the scenarios they run: no held-out draw may equal a
// training draw of any task (InputError naming the task).
Suite load_suite(const std::string& path, const SuiteOverrides& o = {});
Suite suite_from_json(const json& j, const std::string& base_dir, const SuiteOverrides& o = {});

// The controller section of a controller of `type` on a task's scenario: the
// scenario's virtual law (k1, k2, D, eq38_cross_gains) and, for binn_ntsm/ntsm
// on a binn_ntsm/ntsm scenario, its printed gains; then `fixed`.
json task_controller_section(const std::string& type, const json& fixed, const json& scenario);

// The scenario one controller runs on one draw: the draw's scenario with the
// controller's section and, when given, its tuned gains (tuned_keys order).
json controller_scenario(const Suite& s, std::size_t c, std::size_t t, const json& draw_scenario,
                         const std::vector<double>* gains);
// The start gains of controller c (tuned_keys order): the first task's values.
std::vector<double> start_gains(const Suite& s, std::size_t c);

// The primary family (analysis.hpp): every baseline against the proposed
// controller on every task and overall.
long family_size(const Suite& s);

}  // namespace usv
