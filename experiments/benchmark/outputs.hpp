// The writers of the run stages' files (outputs.cpp); formats fixed by
// experiments/benchmark/analysis.hpp. Not a public interface.
#pragma once

#include <string>
#include <vector>

#include "experiments/benchmark/internal.hpp"

namespace usv {
namespace benchmark_detail {

// design.json: the resolved suite and profile, the draws' seeds, the family,
// the design check and the normalisers (src: their sources, tune's rules).
json design_json(const Suite& s, const Norms& n, const std::vector<std::vector<std::string>>& src, double smallest_p,
                 bool forced, const std::string& fingerprint);
// The header of per_draw.csv and the rows of controller c (tuning seed value) on `refs`.
std::string per_draw_header();
std::vector<std::string> draw_rows(const Suite& s, const Norms& n, std::size_t c, std::uint64_t tuning_seed,
                                   const std::vector<DrawRef>& refs, const std::vector<RunMetrics>& m);
// The record of one tuning seed (tuning.json, tuned/<c>/seed<k>.json) and its history CSV.
json seed_json(const Suite& s, std::size_t c, const SeedTune& st);
std::string history_csv(const Suite& s, std::size_t c, const SeedTune& st);
// tuned/<c>/<task>.json (runnable, the chosen gains) and tuned/<c>/seed<k>.json.
void write_tuned(const Suite& s, const BenchmarkOptions& opt, std::size_t c, const std::vector<SeedTune>& seeds,
                 std::size_t chosen);
// tracks/<task>/<c>.csv: held-out draw 0 of task t under gains x (about 1000 rows).
void write_track(const Suite& s, const BenchmarkOptions& opt, std::size_t c, std::size_t t, const std::vector<double>& x);

}  // namespace benchmark_detail
}  // namespace usv
