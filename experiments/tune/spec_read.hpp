// Readers of the sections of a tune file, shared by experiments/tune/spec.cpp
// and the suite reader of experiments/benchmark/. Every error is an InputError naming its key.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/json_file.hpp"

#include "experiments/tune/tune.hpp"

namespace usv {
namespace tune_detail {

using usv::load_maybe_path;  // core/json_file.hpp
// Builds `scenario`; an InputError gets `what` in front.
void check_builds(const json& scenario, const std::string& what);
// A finite number at `key` (its default when absent and not required).
double read_number(ParamReader& r, const char* key, bool required, double def);
// A seed: 0 .. 2^64 - 1 (an integer, a string of digits, or a whole float below 2^53); `def` when absent.
std::uint64_t read_seed(ParamReader& r, const char* key, std::uint64_t def);
// The numeric base value at a dotted key, or an InputError naming `path.field`.
double base_number(const json& base, const std::string& key, const std::string& path, const char* field);
// A deterministic metric of analysis/metric_schema.hpp named at "metric".
Metric read_metric(ParamReader& r);
// A training or test set: {scenarios: [{label, set}]} or {sweep, seed, draws} over s.base.
std::vector<TuneDraw> read_draws(const json* j, const std::string& path, const TuneSpec& s,
                                 const std::string& base_dir, std::string* sweep_id, std::uint64_t* sweep_seed);
// The run a draw makes (held_out.cpp): its resolved scenario without description and the tuned keys.
json run_identity(const TuneSpec& s, const json& scenario);
// Refuses a test draw that runs what a training draw runs (exit 2 naming test.seed or test.scenarios.K.set).
void check_disjoint(const TuneSpec& s, bool test_is_sweep, std::uint64_t test_seed);
// "objective" (required) into s.terms, s.constraints, the penalties.
void read_objective(ParamReader& rd, TuneSpec& s);
// "optimizer" (optional) into s.optimizer, with the polish and BOBYQA defaults applied.
void read_optimizer(ParamReader& rd, TuneSpec& s);

}  // namespace tune_detail
}  // namespace usv
