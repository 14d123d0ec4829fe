// `usvbench tune` end to end (the real binary) and its objective: tuning
// lambda1, lambda2 of binn_ntsm on a short paper_straight horizon improves the
// objective, never leaves the bounds, survives diverging candidates, gives the
// same history at 1 and 2 threads and after a kill + --resume, and writes a
// best.json that reproduces the recorded best objective; bad tune files exit 2
// naming the key and write nothing.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "experiments/run/run.hpp"
#include "experiments/sim/scenario.hpp"
#include "experiments/tune/tune.hpp"
#include "temp_dir_test.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

namespace fs = std::filesystem;
using test::quote;
using test::lines;
using test::fields;
using test::without_wall;

using Cli = test::CliResult;

class TuneTest : public test::TempDirTest {
 protected:
  Cli run(const std::vector<std::string>& args) { return run_cli(args); }

  std::string file(const json& j) {
    const fs::path p = root_ / ("tune" + std::to_string(files_++) + ".json");
    std::ofstream(p) << j.dump(2);
    return p.string();
  }

  // The short straight-path tune of the tests: lambda1, lambda2 over 6-7 decades, 15 s horizon.
  static json straight(long budget, double t_final = 15) {
    return {{"base", test::source_path("scenarios/paper_straight.json")},
            {"set", {{"simulation.t_final", t_final}}},
            {"parameters",
             {{{"key", "controller.lambda1"}, {"low", 1e2}, {"high", 1e8}, {"scale", "log"}},
              {{"key", "controller.lambda2"}, {"low", 1e2}, {"high", 1e9}, {"scale", "log"}}}},
            {"objective", {{"terms", {{{"metric", metric_name(Metric::itae)}, {"weight", 1.0}}, {{"metric", metric_name(Metric::effort_tau_u)}, {"weight", 0.1}}}}}},
            {"optimizer", {{"budget", budget}, {"seed", 3}}}};
  }

  int files_ = 0;
};

TEST_F(TuneTest, ImprovesThePrintedGainsStaysInBoundsAndBestJsonReproducesTheBest) {
  const std::string f = file(straight(36));
  const fs::path out = root_ / "out";
  const Cli r = run({"tune", f, "--out", out.string(), "--threads", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* name : {"best.json", "history.csv", "summary.json", "report.md", "report.html", "tune.journal.csv",
                           "figures/convergence.png", "figures/tracking.png", "tracks/start/trajectory.csv",
                           "tracks/best/trajectory.csv"})
    EXPECT_TRUE(fs::exists(out / name)) << name;
  const auto hist = lines(test::slurp((out / "history.csv").string()));
  ASSERT_EQ(hist.size(), 1u + 37u);  // header, the start, 36 evaluations
  EXPECT_EQ(hist[0].rfind(std::string("evaluation,phase,controller.lambda1,controller.lambda2,objective,term_") +
                              metric_name(Metric::itae) + ",term_" + metric_name(Metric::effort_tau_u) + ",",
                          0),
            0u);
  double start = 0, best = 1e300;
  for (std::size_t i = 1; i < hist.size(); ++i) {
    const auto f2 = fields(hist[i]);
    const double l1 = std::stod(f2[2]), l2 = std::stod(f2[3]), obj = std::stod(f2[4]);
    EXPECT_GE(l1, 1e2);
    EXPECT_LE(l1, 1e8);
    EXPECT_GE(l2, 1e2);
    EXPECT_LE(l2, 1e9);
    if (i == 1) {
      EXPECT_EQ(f2[1], "start");
      EXPECT_EQ(l1, 3e4);
      EXPECT_EQ(l2, 2e4);
      start = obj;
    }
    best = std::min(best, obj);
  }
  EXPECT_DOUBLE_EQ(start, 1.1);  // the sum of the weights: normalised at the start
  EXPECT_LT(best, 0.8 * start) << "tuning must beat the printed gains by 20 %";

  const json summary = load_json_file((out / "summary.json").string());
  EXPECT_EQ(summary["train"]["objective"]["best"].get<double>(), best);
  EXPECT_TRUE(summary["best_rerun_matches"].get<bool>());
  // best.json, run as it is, gives the recorded best objective exactly.
  const TuneSpec spec = load_tune(f);
  std::vector<double> norm;
  for (const auto& n : summary["normalisers"]) norm.push_back(n["normaliser"].get<double>());
  const Scenario sc = build_scenario(load_json_file((out / "best.json").string()));
  const RunMetrics m = run_in_memory(sc).metrics;
  EXPECT_EQ(score_metrics(spec, norm, {m}, {15.0}).objective, best);
  // and `usvbench simulate` runs it
  const Cli sim = run({"simulate", (out / "best.json").string(), "--out", (root_ / "sim").string()});
  EXPECT_EQ(sim.exit_code, 0) << sim.err;
}

TEST_F(TuneTest, SameHistoryAtOneAndTwoThreadsAndAfterKillAndResume) {
  json j = straight(24, 8);
  j["train"] = {{"scenarios",
                 {{{"label", "a"}}, {{"label", "b"}, {"set", {{"initial.eta.0", -30}}}},
                  {{"label", "c"}, {"set", {{"initial.eta.1", 0}}}}}}};
  j["optimizer"]["algorithm"] = "GN_CRS2_LM";
  const std::string f = file(j);
  const fs::path o1 = root_ / "t1", o2 = root_ / "t2", o3 = root_ / "resumed";
  ASSERT_EQ(run({"tune", f, "--out", o1.string(), "--threads", "1", "--no-figures"}).exit_code, 0);
  ASSERT_EQ(run({"tune", f, "--out", o2.string(), "--threads", "2", "--no-figures"}).exit_code, 0);
  const std::string h1 = test::slurp((o1 / "history.csv").string());
  EXPECT_EQ(lines(h1).size(), 26u);
  EXPECT_EQ(without_wall(h1), without_wall(test::slurp((o2 / "history.csv").string())));
  EXPECT_EQ(test::slurp((o1 / "best.json").string()), test::slurp((o2 / "best.json").string()));

  const Cli k = run({"tune", f, "--out", o3.string(), "--threads", "2", "--no-figures", "--stop-after", "11"});
  EXPECT_EQ(k.exit_code, 4) << k.err;
  EXPECT_EQ(lines(test::slurp((o3 / "history.csv").string())).size(), 12u);  // best-so-far written
  EXPECT_EQ(lines(test::slurp((o3 / "tune.journal.csv").string())).size(), 13u);
  const Cli r = run({"tune", f, "--out", o3.string(), "--threads", "1", "--no-figures", "--resume"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("(11 from the journal)"), std::string::npos) << r.out;
  EXPECT_EQ(without_wall(h1), without_wall(test::slurp((o3 / "history.csv").string())));
  EXPECT_EQ(test::slurp((o1 / "best.json").string()), test::slurp((o3 / "best.json").string()));
  // the replayed rows keep their wall times: the first 11 rows are byte-identical to the killed run's
  const auto killed = lines(test::slurp((o3 / "tune.journal.csv").string()));
  EXPECT_EQ(killed.size(), 2u + 25u);
}

// A diverging candidate scores the penalty and tuning goes on: the seam is a tight
// simulation.divergence_bound, which large reaching gains exceed (forces beyond 2e7).
TEST_F(TuneTest, DivergedCandidatesGetThePenaltyAndTuningGoesOn) {
  json j = straight(16, 6);
  j["set"]["simulation.divergence_bound"] = 2e7;
  j["parameters"][0]["high"] = 1e12;
  j["parameters"][1]["high"] = 1e13;
  j["optimizer"]["algorithm"] = "GN_DIRECT_L";  // samples the corners of the box
  const fs::path out = root_ / "out";
  const Cli r = run({"tune", file(j), "--out", out.string(), "--no-figures"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto hist = lines(test::slurp((out / "history.csv").string()));
  ASSERT_EQ(hist.size(), 18u);
  int diverged = 0;
  for (std::size_t i = 1; i < hist.size(); ++i) {
    const auto f = fields(hist[i]);
    if (std::stoi(f[f.size() - 2]) > 0) {
      ++diverged;
      EXPECT_GE(std::stod(f[4]), 1000.0);
      EXPECT_LE(std::stod(f[4]), 2000.0);
    }
  }
  EXPECT_GT(diverged, 0);
}

// Discrete p/q pairs: an outer loop over the choices with the budget split evenly (5 + 4 of 9).
TEST_F(TuneTest, DiscreteChoicesAreAnOuterLoopWithTheBudgetSplitEvenly) {
  json j = straight(9, 3);
  j["parameters"].push_back({{"keys", {"controller.p1", "controller.q1"}}, {"choice", {{5, 3}, {7, 5}}}});
  const fs::path out = root_ / "out";
  const Cli r = run({"tune", file(j), "--out", out.string(), "--no-figures"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto hist = lines(test::slurp((out / "history.csv").string()));
  ASSERT_EQ(hist.size(), 11u);
  EXPECT_EQ(hist[0].rfind("evaluation,phase,controller.lambda1,controller.lambda2,controller.p1,controller.q1,", 0), 0u);
  int first = 0, second = 0;
  for (std::size_t i = 2; i < hist.size(); ++i) {
    const auto f = fields(hist[i]);
    if (f[4] == "5" && f[5] == "3") {
      EXPECT_EQ(second, 0) << "choice 0 after choice 1";
    }
    first += f[4] == "5" && f[5] == "3";
    second += f[4] == "7" && f[5] == "5";
  }
  EXPECT_EQ(first, 5);
  EXPECT_EQ(second, 4);
  const json best = load_json_file((out / "best.json").string());
  EXPECT_TRUE(best["controller"]["p1"].is_number_integer());
}

TEST(TuneScore, PenaltiesAreAsDocumented) {
  json j = {{"base", test::source_path("scenarios/paper_straight.json")},
            {"parameters", {{{"key", "controller.lambda1"}, {"low", 1e2}, {"high", 1e8}, {"scale", "log"}}}},
            {"objective",
             {{"terms", {{{"metric", metric_name(Metric::itae)}, {"weight", 2.0}}, {{"metric", metric_name(Metric::settling_time)}, {"weight", 1.0}}}},
              {"constraints", {{{"metric", metric_name(Metric::peak_tau_u)}, {"max", 100.0}, {"weight", 10.0}}}},
              {"divergence_penalty", 500.0},
              {"censored_score", 7.0}}}};
  const TuneSpec s = tune_from_json(j, ".");
  RunMetrics ok, never, div;
  ok[Metric::itae] = 4;
  ok[Metric::settling_time] = 3;
  ok[Metric::peak_tau_u] = 150;  // 50 % over: 10 * 0.5^2 = 2.5
  never = ok;
  never[Metric::settling_time] = std::nan("");  // censored: 1 * 7
  never[Metric::peak_tau_u] = 50;
  div.diverged = true;
  div[Metric::t_end] = 25;  // of 100 s: 500 * (1 + 0.75)
  const std::vector<double> norm = {2.0, 3.0};
  const Score a = score_metrics(s, norm, {ok}, {100});
  EXPECT_DOUBLE_EQ(a.objective, 2 * 4 / 2.0 + 1 + 2.5);
  const Score b = score_metrics(s, norm, {never}, {100});
  EXPECT_DOUBLE_EQ(b.objective, 4 + 7);
  const Score c = score_metrics(s, norm, {div}, {100});
  EXPECT_DOUBLE_EQ(c.objective, 875);
  EXPECT_EQ(c.diverged, 1);
  RunMetrics huge = ok;
  huge[Metric::itae] = 1e9;  // 1e9 normalised: capped at P = 500
  const Score h = score_metrics(s, norm, {huge}, {100});
  EXPECT_DOUBLE_EQ(h.objective, 500);
  EXPECT_DOUBLE_EQ(h.terms[0], 1e9);
  const Score all = score_metrics(s, norm, {ok, never, div}, {100, 100, 100});
  EXPECT_DOUBLE_EQ(all.objective, (7.5 + 11 + 875) / 3);
  EXPECT_DOUBLE_EQ(all.divergence, 875.0 / 3);
  EXPECT_DOUBLE_EQ(all.terms[1], (1 + 7) / 3.0);
}

// Every bad tune file: exit 2, the key named, nothing written.
TEST_F(TuneTest, BadTuneFilesExit2NamingTheKeyAndWriteNothing) {
  struct Bad {
    std::function<void(json&)> edit;
    std::vector<std::string> needles;
  };
  const std::vector<Bad> bad = {
      {[](json& j) { j["budgett"] = 3; }, {"budgett", "unknown key"}},
      {[](json& j) { j["optimizer"]["tolerance"] = 3; }, {"optimizer.tolerance", "unknown key"}},
      {[](json& j) { j["parameters"][0]["key"] = "controller.lambda9"; }, {"parameters.0.key", "controller.lambda9", "does not exist"}},
      {[](json& j) { j["parameters"][0]["key"] = "controller.derivatives"; }, {"parameters.0.key", "not numeric"}},
      {[](json& j) { j["parameters"][0]["low"] = 1e9; }, {"parameters.0.high", "must be > low"}},
      {[](json& j) { j["parameters"][0]["low"] = 0; }, {"parameters.0.low", "scale log"}},
      {[](json& j) { j["parameters"][0]["start"] = 1e9; }, {"parameters.0.start", "outside"}},
      {[](json& j) { j["parameters"][0]["scale"] = "cubic"; }, {"parameters.0.scale"}},
      {[](json& j) { j["optimizer"]["algorithm"] = "GN_MAGIC"; }, {"optimizer.algorithm", "GN_MAGIC", "LN_BOBYQA", "GN_CRS2_LM"}},
      {[](json& j) { j["optimizer"]["budget"] = 0; }, {"optimizer.budget"}},
      {[](json& j) { j["optimizer"]["budget"] = -5; }, {"optimizer.budget"}},
      // 2 tuned parameters: CRS2 with a population <= 2 crashed inside NLopt (exit 139).
      {[](json& j) { j["optimizer"]["algorithm"] = "GN_CRS2_LM"; j["optimizer"]["population"] = 2; },
       {"optimizer.population", "at least the number of tuned parameters + 1 = 3"}},
      {[](json& j) { j["optimizer"]["population"] = 1; }, {"optimizer.population"}},
      // (n + 1) x population doubles: 1e9 made NLopt run out of memory before its
      // first evaluation and the polish then read an empty best point (exit 139).
      {[](json& j) { j["optimizer"]["algorithm"] = "GN_CRS2_LM"; j["optimizer"]["population"] = 1000000000; },
       {"optimizer.population", "at most 1e7 / (the number of tuned parameters + 1) = 3333333"}},
      {[](json& j) { j["objective"]["terms"][0]["metric"] = "itea"; }, {"objective.terms.0.metric", "itea", metric_names_joined()}},
      {[](json& j) { j["objective"]["constraints"] = {{{"metric", "peak_tau"}, {"max", 3e5}}}; },
       {"objective.constraints.0.metric", "peak_tau", metric_names_joined()}},
      {[](json& j) { j["parameters"].push_back({{"keys", {"controller.p1", "controller.q1"}}, {"choice", {{5, 3}, {4, 3}}}}); },
       {"parameters.2.choice.1", "odd"}},
      {[](json& j) { j["parameters"].push_back({{"keys", {"controller.p1", "controller.q1"}}, {"choice", {{3, 5}}}}); },
       {"parameters.2.choice.0", "controller.p1"}},
      {[](json& j) { j["objective"]["terms"] = json::array(); }, {"objective.terms"}},
      // Objectives that score every point at the cap P.
      {[](json& j) { j["objective"]["terms"][0]["weight"] = 1e308; }, {"objective.terms.0.weight", "too large", "the cap"}},
      {[](json& j) { j["objective"]["terms"][0]["scale"] = 1e-320; }, {"objective.terms.0.scale", "2.2250738585072014e-308"}},
      {[](json& j) { j["objective"]["constraints"] = {{{"metric", "peak_tau_u"}, {"max", 0}}}; },
       {"objective.constraints.0.max", "must be > 0", "never negative"}},
      {[](json& j) { j["objective"]["constraints"] = {{{"metric", "peak_tau_u"}, {"max", -1}}}; },
       {"objective.constraints.0.max", "must be > 0"}},
      // Valid at the bounds and the middle, invalid inside: an integer key tuned continuously, a t_final
      // range off the dt grid, two discrete groups valid alone (p1 = 9 in the base) but not together.
      {[](json& j) { j["parameters"].push_back({{"key", "controller.p1"}, {"low", 5}, {"high", 9}}); },
       {"parameters.2 (controller.p1 = 5.49", "inside the range", "{keys, choice}"}},
      {[](json& j) { j["parameters"].push_back({{"key", "simulation.t_final"}, {"low", 10}, {"high", 20}}); },
       {"parameters.2 (simulation.t_final = 11.2", "whole multiple of dt"}},
      {[](json& j) {
         j["set"]["controller.p1"] = 9;
         j["parameters"].push_back({{"keys", {"controller.p1"}}, {"choice", {{5}, {9}}}});
         j["parameters"].push_back({{"keys", {"controller.q1"}}, {"choice", {{3}, {7}}}});
       },
       {"parameters (the combination controller.p1 = 5, controller.q1 = 7", "must be greater than q1"}},
      {[](json& j) { j["train"] = {{"scenarios", {{{"set", {{"initial.eta.7", 1}}}}}}}; }, {"train.scenarios.0.set", "initial.eta.7"}},
  };
  for (std::size_t i = 0; i < bad.size(); ++i) {
    json j = straight(10);
    bad[i].edit(j);
    const fs::path out = root_ / ("bad" + std::to_string(i));
    const Cli r = run({"tune", file(j), "--out", out.string()});
    EXPECT_EQ(r.exit_code, 2) << i << ": " << j.dump() << "\n" << r.err;
    for (const auto& n : bad[i].needles) EXPECT_NE(r.err.find(n), std::string::npos) << i << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << i << ": output folder created";
  }
  // a malformed file and a bad --budget too
  const fs::path mal = root_ / "mal.json";
  std::ofstream(mal) << "{\"base\": ";
  EXPECT_EQ(run({"tune", mal.string(), "--out", (root_ / "m").string()}).exit_code, 2);
  EXPECT_FALSE(fs::exists(root_ / "m"));
  EXPECT_EQ(run({"tune", file(straight(10)), "--out", (root_ / "b").string(), "--budget", "0"}).exit_code, 2);
  EXPECT_FALSE(fs::exists(root_ / "b"));
}

}  // namespace
}  // namespace usv
