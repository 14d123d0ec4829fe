// The statistics stage of `usvbench benchmark` (experiments/benchmark/analysis.hpp)
// on synthetic folders with known effects (benchmark_fixture.hpp): a clear
// shift gives "better"/"worse", no shift "not distinguishable", a verdict that
// flips with the tuning seed "not robust to tuning"; the Holm column is
// holm_adjust of the raw column; a fixed data set is checked against scipy
// 1.10 / numpy 1.24 (the Python is quoted). Its outputs: benchmark_analysis_outputs_test.cpp.
#include <gtest/gtest.h>

#include <filesystem>

#include "analysis/statistics.hpp"
#include "benchmark_analysis_fixture.hpp"
#include "core/io.hpp"
#include "core/json_file.hpp"
#include "experiments/benchmark/analysis.hpp"
#include "experiments/io/result_kind.hpp"
#include "temp_dir_test.hpp"

namespace usv::test {
namespace {

namespace fs = std::filesystem;

TEST_F(BenchmarkAnalysis, ClearShiftIsBetterOrWorseAndNoShiftIsNotDistinguishable) {
  SyntheticBenchmark b;
  b.tasks = {{"straight", 1.0, 128}, {"circle", 2.0, 128}};
  b.controllers = {"binn_ntsm", "smc", "ntsm", "nftsm"};
  b.chosen = {1, 1, 1, 1};
  // smc +1 (binn_ntsm better), nftsm -1 (binn_ntsm worse), ntsm the same distribution.
  b.score = [](int t, int c, int s, int i) { return crn(t, c, s, i, c == 1 ? 1.0 : c == 3 ? -1.0 : 0.0); };
  const std::string d = run(b);
  const json v = load_json_file(d + "/verdicts.json");
  for (const char* task : {"straight", "circle", "overall"}) {
    EXPECT_EQ(comparison(v, "smc", task)["verdict"], "better") << task;
    EXPECT_EQ(comparison(v, "nftsm", task)["verdict"], "worse") << task;
    EXPECT_EQ(comparison(v, "ntsm", task)["verdict"], "not distinguishable at alpha") << task;
    EXPECT_EQ(comparison(v, "smc", task)["tuning"], "robust") << task;
    // The shift of 1 lies in the median difference's interval, far from 0.
    const json& md = comparison(v, "smc", task)["median_difference"];
    EXPECT_LT(md["lower"].get<double>(), -0.85);
    EXPECT_GT(md["upper"].get<double>(), -1.15);
    EXPECT_GT(comparison(v, "smc", task)["win_rate"]["lower"].get<double>(), 0.9);
  }
  // Own noise 0.3 per controller: differences of sd 0.3 sqrt 2; MDE at alpha / 9, n = 128 (benchmark_stats_test).
  const json& s = comparison(v, "ntsm", "straight");
  EXPECT_GT(s["minimum_detectable_effect"].get<double>(), 0.3 * std::sqrt(2.0) * 0.32693593850580027 * 0.8);
  EXPECT_LT(s["minimum_detectable_effect"].get<double>(), 0.3 * std::sqrt(2.0) * 0.32693593850580027 * 1.2);
  EXPECT_EQ(v["family"]["size"], 9);
  const json lb = load_json_file(d + "/leaderboard.json");
  EXPECT_EQ(board_row(lb, "nftsm", "overall")["p_rank1"].get<double>(), 1.0);
  EXPECT_EQ(board_row(lb, "smc", "overall")["mean_rank"]["estimate"].get<double>(), 4.0);
  // Exchangeable binn_ntsm and ntsm share ranks 2 and 3.
  const double p2 = board_row(lb, "binn_ntsm", "straight")["mean_rank"]["estimate"].get<double>();
  const double p3 = board_row(lb, "ntsm", "straight")["mean_rank"]["estimate"].get<double>();
  EXPECT_NEAR(p2 + p3, 5.0, 1e-12);
}

TEST_F(BenchmarkAnalysis, AForcedDesignThatCannotConcludeGivesNoVerdictAndTiesKeepTheExactFloor) {
  // 6 draws, every difference exactly 1 (tied): the exact two-sided floor is 2 / 2^6.
  SyntheticBenchmark b;
  b.tasks = {{"straight", 1.0, 6}};
  b.controllers = {"binn_ntsm", "smc"};
  b.chosen = {1, 1};
  b.score = [](int, int c, int, int) { return c == 1 ? 2.0 : 1.0; };
  b.forced = true;
  b.smallest_p = 2 * 2.0 / 64;  // family of 2 (straight, overall)
  const json v = load_json_file(run(b) + "/verdicts.json");
  for (const char* task : {"straight", "overall"}) {
    EXPECT_GE(comparison(v, "smc", task)["wilcoxon"]["p"].get<double>(), 2.0 / 64) << task;
    EXPECT_EQ(comparison(v, "smc", task)["verdict"], "not distinguishable at alpha") << task;
  }
  // The same data under a design said to conclude: the normal approximation with ties gives
  // p = 0.0197 (z = 10 / sqrt(18.375)), Holm 0.039, "better"; the exact floor gives Holm
  // 2 x 2/64 = 0.0625 > alpha.
  b.forced = false;
  b.smallest_p = 1e-9;
  const json w = load_json_file(run(b, "bench2") + "/verdicts.json");
  EXPECT_EQ(comparison(w, "smc", "straight")["verdict"], "not distinguishable at alpha");
  EXPECT_DOUBLE_EQ(comparison(w, "smc", "straight")["holm_p"].get<double>(), 0.0625);
}

TEST_F(BenchmarkAnalysis, AVerdictThatFlipsWithTheTuningSeedIsNotRobust) {
  SyntheticBenchmark b;
  b.tasks = {{"straight", 1.0, 100}};
  b.controllers = {"binn_ntsm", "ntsm"};
  b.chosen = {1, 1};
  // Under seed 1's gains ntsm is worse by 1, under seed 2's better by 1.
  b.score = [](int t, int c, int s, int i) { return crn(t, c, s, i, c == 1 ? (s == 1 ? 1.0 : -1.0) : 0.0); };
  const json v = load_json_file(run(b) + "/verdicts.json");
  const json& c = comparison(v, "ntsm", "straight");
  EXPECT_EQ(c["verdict"], "better");
  EXPECT_EQ(c["tuning"], "not robust to tuning");
  EXPECT_EQ(c["by_tuning_seed"][0]["verdict"], "better");
  EXPECT_EQ(c["by_tuning_seed"][1]["verdict"], "worse");
  EXPECT_NE(c["statement"].get<std::string>().find("not robust to tuning"), std::string::npos);
}

TEST_F(BenchmarkAnalysis, HolmColumnIsHolmOfTheRawColumn) {
  SyntheticBenchmark b;
  b.tasks = {{"straight", 1.0, 40}, {"circle", 1.0, 40}};
  b.score = [](int t, int c, int s, int i) { return crn(t, c, s, i, 0.15 * c); };
  const json v = load_json_file(run(b) + "/verdicts.json");
  std::vector<double> raw, holm;
  for (const auto& c : v["comparisons"]) {
    raw.push_back(c["wilcoxon"]["p"].get<double>());
    holm.push_back(c["holm_p"].get<double>());
  }
  ASSERT_EQ(raw.size(), 6u);
  EXPECT_EQ(holm, stats::holm_adjust(raw));
}

TEST_F(BenchmarkAnalysis, FixedDataMatchScipy) {
  // import numpy as np, scipy.stats as st
  // ba = [1.0,1.2,0.8,1.5,0.9,1.1,1.3,0.7,1.0,1.4,0.95,1.05]; sa = ba + da
  // da = [0.31,0.52,-0.13,0.84,0.22,0.47,0.66,-0.07,0.38,0.93,0.17,0.29]
  // bb = [2.0,2.1,1.9,2.4,2.2,1.8,2.05,2.3,1.95,2.15,2.25,1.85]; sb = bb + db
  // db = [0.11,-0.24,0.05,-0.33,0.16,-0.02,0.27,-0.19,0.08,-0.41,0.14,0.36]
  // overall = (a + 3 b) / 4; d = binn_ntsm - smc; st.wilcoxon(d, method='exact').pvalue, np.median(d)
  static const double ba[] = {1.0, 1.2, 0.8, 1.5, 0.9, 1.1, 1.3, 0.7, 1.0, 1.4, 0.95, 1.05};
  static const double da[] = {0.31, 0.52, -0.13, 0.84, 0.22, 0.47, 0.66, -0.07, 0.38, 0.93, 0.17, 0.29};
  static const double bb[] = {2.0, 2.1, 1.9, 2.4, 2.2, 1.8, 2.05, 2.3, 1.95, 2.15, 2.25, 1.85};
  static const double db[] = {0.11, -0.24, 0.05, -0.33, 0.16, -0.02, 0.27, -0.19, 0.08, -0.41, 0.14, 0.36};
  SyntheticBenchmark b;
  b.controllers = {"binn_ntsm", "smc"};
  b.chosen = {1, 1};
  b.seeds = {1};
  b.tasks = {{"a", 1.0, 12}, {"b", 3.0, 12}};
  b.score = [](int t, int c, int, int i) {
    const double base = t == 0 ? ba[i] : bb[i];
    return c == 0 ? base : base + (t == 0 ? da[i] : db[i]);
  };
  const std::string d = run(b);
  const json v = load_json_file(d + "/verdicts.json");
  const json &a = comparison(v, "smc", "a"), &bt = comparison(v, "smc", "b"), &o = comparison(v, "smc", "overall");
  EXPECT_NEAR(a["wilcoxon"]["p"].get<double>(), 0.00244140625, 1e-15);
  EXPECT_NEAR(bt["wilcoxon"]["p"].get<double>(), 0.9697265625, 1e-15);
  EXPECT_NEAR(o["wilcoxon"]["p"].get<double>(), 0.09228515625, 1e-15);
  // Holm over the three (by hand from the sorted p: 3 p1, max(., 2 p2), max(., p3)).
  EXPECT_NEAR(a["holm_p"].get<double>(), 0.00732421875, 1e-15);
  EXPECT_NEAR(bt["holm_p"].get<double>(), 0.9697265625, 1e-15);
  EXPECT_NEAR(o["holm_p"].get<double>(), 0.1845703125, 1e-15);
  EXPECT_NEAR(a["median_difference"]["estimate"].get<double>(), -0.345, 1e-12);
  EXPECT_NEAR(bt["median_difference"]["estimate"].get<double>(), -0.065, 1e-12);
  EXPECT_NEAR(o["median_difference"]["estimate"].get<double>(), -0.125, 1e-12);
  EXPECT_NEAR(a["win_rate"]["estimate"].get<double>(), 10.0 / 12, 1e-15);
  EXPECT_NEAR(o["win_rate"]["estimate"].get<double>(), 8.0 / 12, 1e-15);
  EXPECT_EQ(a["verdict"], "better");
  EXPECT_EQ(bt["verdict"], "not distinguishable at alpha");
  EXPECT_EQ(o["verdict"], "not distinguishable at alpha");
  // MDE: (norm.ppf(1 - 0.05/3/2) + norm.ppf(0.8)) * np.std(d, ddof=1) / np.sqrt(12 * 3 / np.pi) for task a
  EXPECT_NEAR(a["minimum_detectable_effect"].get<double>(), (2.3939797998185104 + 0.8416212335729143) * 0.3254961248198314 /
                                                              std::sqrt(12 * 3 / 3.141592653589793), 1e-12);
  // Leaderboard: numpy medians of each controller's scores.
  const json lb = load_json_file(d + "/leaderboard.json");
  EXPECT_NEAR(board_row(lb, "binn_ntsm", "a")["median_score"]["estimate"].get<double>(), 1.025, 1e-12);  // np.median(ba)
  EXPECT_NEAR(board_row(lb, "smc", "a")["win_rate_vs_proposed"]["estimate"].get<double>(), 2.0 / 12, 1e-15);
}

TEST_F(BenchmarkAnalysis, DivergenceRateCarriesItsWilsonInterval) {
  SyntheticBenchmark b;
  b.tasks = {{"straight", 1.0, 128}};
  b.diverged = [](int, int c, int, int i) { return c == 1 && i % 40 == 0; };  // draws 0, 40, 80, 120
  const json lb = load_json_file(run(b) + "/leaderboard.json");
  const json& r = board_row(lb, "smc", "straight")["divergence_rate"];
  const auto w = stats::wilson_interval(4, 128);
  EXPECT_EQ(r["diverged"], 4);
  EXPECT_DOUBLE_EQ(r["estimate"].get<double>(), 4.0 / 128);
  EXPECT_DOUBLE_EQ(r["lower"].get<double>(), w.lower);
  EXPECT_DOUBLE_EQ(r["upper"].get<double>(), w.upper);
  EXPECT_EQ(board_row(lb, "smc", "overall")["divergence_rate"]["diverged"], 4);
}

TEST_F(BenchmarkAnalysis, ClaimsAreEvaluatedPerDrawOnEveryTask) {
  SyntheticBenchmark b;
  b.tasks = {{"straight", 1.0, 50}, {"circle", 1.0, 50}};
  b.score = [](int t, int c, int s, int i) { return crn(t, c, s, i, 0.0); };
  // binn_ntsm settles 2 s earlier than smc on every draw (C1); every run settles (C9);
  // NESO error 10 % of the disturbance (C7); other metrics equal (not shown).
  b.metric = [](int t, int c, int, int i, Metric m) {
    const double e = 0.1 * synthetic_normal(3, t, c, i);
    if (m == Metric::settling_time) return 10.0 + e + (c == 1 ? 2.0 : 0.0);
    if (m == Metric::settling_time_velocity) return 12.0;
    if (m == Metric::dist_rms_error_u || m == Metric::dist_rms_error_v || m == Metric::dist_rms_error_r) return 0.1;
    if (m == Metric::dist_rms_u || m == Metric::dist_rms_v || m == Metric::dist_rms_r) return 1.0;
    return 1.0;
  };
  const json v = load_json_file(run(b) + "/verdicts.json");
  std::map<std::string, std::string> verdict;
  for (const auto& c : v["claims"]["results"]) verdict[c["id"]] = c["verdict"];
  EXPECT_EQ(verdict["C1"], "holds");
  EXPECT_EQ(verdict["C2"], "does not hold");  // equal: not shown on any task
  EXPECT_EQ(verdict["C4"], "not testable");   // no nftsm in the suite
  EXPECT_EQ(verdict["C7"], "holds");
  EXPECT_EQ(verdict["C8"], "not testable");   // no binn_ntsm-ndob
  EXPECT_EQ(verdict["C9"], "holds");
  // Secondary (descriptive): smc's median settling time is 12 + 0.1 N(0, 1) over 50 draws.
  for (const auto& r : v["secondary"]["rows"]) {
    if (r["task"] == "straight" && r["controller"] == "smc") {
      EXPECT_NEAR(r["median"]["settling_time"].get<double>(), 12.0, 0.05);
    }
  }
  // Claims family: C1, C2, C3 (1 metric), C5 and C6 (2 metrics) on 2 tasks against smc/ntsm.
  EXPECT_EQ(v["claims"]["family"]["size"], 2 * (1 + 1 + 1 + 2 + 2));
}

}  // namespace
}  // namespace usv::test
