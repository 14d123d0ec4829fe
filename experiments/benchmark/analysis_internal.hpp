// The statistics stage's view of a benchmark folder (experiments/benchmark/analysis.hpp):
// the inputs read and checked (analysis_input.cpp), and the pieces that turn
// them into the leaderboard (leaderboard.cpp), the verdicts (verdicts.cpp,
// verdicts_claims.cpp, verdicts_secondary.cpp) and the report (report.cpp).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "analysis/metric_schema.hpp"
#include "analysis/statistics.hpp"
#include "core/params.hpp"

namespace usv::bench_analysis {

// The fixed bootstrap of every interval and rank probability (docs/benchmark_statistics.md).
inline constexpr std::uint64_t kBootstrapSeed = 20;
inline constexpr int kResamples = 2000;
inline constexpr double kLevel = 0.95;

struct DrawResult {
  double score = 0;
  bool diverged = false;
  RunMetrics metrics;
  bool present = false;
};

struct TaskInfo {
  std::string name;
  double weight = 1;
  int heldout = 0;  // held-out draws 0..heldout-1
  int train = -1;   // training draws 0..train-1 (-1: design.json does not say)
};

struct FamilyMember {
  std::string baseline, task;  // task may be "overall"
};

struct Inputs {
  std::string dir;
  std::string proposed;
  std::vector<std::string> controllers;  // proposed first
  std::vector<TaskInfo> tasks;
  std::vector<std::string> seeds;  // tuning seeds, as their decimal text
  std::vector<int> chosen;         // per controller: index into seeds
  double alpha = 0.05;
  bool forced = false;
  double smallest_p = 1;
  std::vector<FamilyMember> family;
  json tuning;  // tuning.json as read
  // heldout[t][c][k][i]: task t, controller c, tuning seed k, draw i.
  std::vector<std::vector<std::vector<std::vector<DrawResult>>>> heldout;
  int overall_draws = 0;  // min over tasks of heldout
};

// Reads and checks DIR/design.json, tuning.json and per_draw.csv; InputError naming file and key.
Inputs read_inputs(const std::string& dir);

int controller_index(const Inputs& in, const std::string& name);  // -1 if absent
int task_index(const Inputs& in, const std::string& name);        // -1 for "overall" or absent

// Held-out scores of controller c under tuning seed k on task t, or on the
// overall endpoint when t == -1 (the task-weighted mean per draw index).
std::vector<double> scores(const Inputs& in, int t, int c, int k);
// The held-out rows of (t, c, k); t >= 0. rows_of: under c's chosen gains.
const std::vector<DrawResult>& rows(const Inputs& in, int t, int c, int k);
inline const std::vector<DrawResult>& rows_of(const Inputs& in, int t, int c) {
  return rows(in, t, c, in.chosen[static_cast<std::size_t>(c)]);
}
// Divergences among those rows (t == -1: all tasks' rows up to overall_draws).
std::pair<long, long> divergences(const Inputs& in, int t, int c, int k);
// "overall" for t == -1, else the task's name.
std::string task_label(const Inputs& in, int t);

// One paired comparison of the proposed controller (a) against a baseline (b).
struct Paired {
  int n = 0;
  stats::ConfidenceInterval median_difference, win_rate;
  stats::WilcoxonResult wilcoxon;
  double sd_difference = 0;
  double mde = 0;  // at alpha / family size
};
Paired paired(const std::vector<double>& a, const std::vector<double>& b, std::uint64_t stream, double alpha_bonferroni,
              bool with_bootstrap = true);
// "better" / "worse" / "not distinguishable at alpha" from the Wilcoxon direction and the adjusted p.
std::string verdict_of(const stats::WilcoxonResult& w, double p_adjusted, double alpha);

json verdicts_json(const Inputs& in);
json leaderboard_json(const Inputs& in);
std::string leaderboard_csv(const json& leaderboard);
json claims_json(const Inputs& in);
json secondary_json(const Inputs& in);  // descriptive medians of the secondary metric families
// report.md and report.html; figures_note empty when the figures were drawn (files listed).
std::pair<std::string, std::string> report_documents(const Inputs& in, const json& leaderboard, const json& verdicts,
                                                     const std::vector<std::string>& figure_files,
                                                     const std::string& figures_note);

}  // namespace usv::bench_analysis
