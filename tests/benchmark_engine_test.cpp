// The run stages of `usvbench benchmark` (experiments/benchmark/benchmark.hpp)
// on a small suite (two tasks of 4 s, two controllers): the suite checks, the
// design check against its formula, held-out draws that are never training
// draws, the files of analysis.hpp, the training score recomputed from
// per_draw.csv, the start's normalised score, the same bytes at 1 and 2
// threads, and --resume at every stage.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "analysis/metric_schema.hpp"
#include "core/json_file.hpp"
#include "experiments/benchmark/benchmark.hpp"
#include "temp_dir_test.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

namespace fs = std::filesystem;

json small_suite() {
  const json me = {{{"key", "model_error.m11"}, {"distribution", "uniform"}, {"low", -0.2}, {"high", 0.2}},
                   {{"key", "model_error.d11"}, {"distribution", "uniform"}, {"low", -0.2}, {"high", 0.2}}};
  const json straight_init = {{{"key", "initial.eta.0"}, {"distribution", "uniform"}, {"low", -60}, {"high", -40}}};
  return {{"description", "test"},
          {"seed", 5},
          {"variables", me},
          {"tasks",
           {{{"name", "straight"}, {"base", test::source_path("scenarios/paper_straight.json")}, {"horizon", 4},
             {"set", {{"vessel.tau_u_max", 3e5}, {"vessel.tau_r_max", 2e6}}}, {"variables", straight_init}},
            {{"name", "circle"}, {"base", test::source_path("scenarios/paper_circle.json")}, {"horizon", 4},
             {"weight", 2}}}},
          {"controllers",
           {{{"name", "binn_ntsm"}, {"type", "binn_ntsm"},
             {"parameters", {{{"key", "controller.lambda1"}, {"low", 1e3}, {"high", 1e6}, {"scale", "log"}},
                             {{"key", "controller.lambda2"}, {"low", 1e3}, {"high", 1e6}, {"scale", "log"}}}}},
            {{"name", "smc"}, {"type", "smc"},
             {"parameters", {{{"key", "controller.k1s"}, {"low", 1e3}, {"high", 1e7}, {"scale", "log"}},
                             {{"key", "controller.k2s"}, {"low", 1e3}, {"high", 1e9}, {"scale", "log"}}}}}}},
          {"objective", {{"terms", {{{"metric", "itae"}, {"weight", 1.0}}, {{"metric", "effort_tau_u"}, {"weight", 0.1}}}}}},
          {"optimizer", {{"algorithm", "LN_BOBYQA"}}},
          {"profiles",
           {{"quick", {{"budget", 3}, {"tuning_seeds", 2}, {"train_draws", 1}, {"heldout", 7}}},
            {"full", {{"budget", 30}, {"tuning_seeds", 3}, {"train_draws", 3}, {"heldout", 100}}}}}};
}

std::string design_error_of(const json& j, const SuiteOverrides& o = {}) {
  try {
    check_design(suite_from_json(j, "", o), false);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

class BenchmarkEngineTest : public test::TempDirTest {
 protected:
  std::string run(const std::string& name, int threads, bool resume = false, BenchmarkResult* res = nullptr) {
    BenchmarkOptions o;
    o.out = (root_ / name).string();
    o.threads = threads;
    o.resume = resume;
    o.figures = false;
    o.analysis = false;
    const BenchmarkResult r = run_benchmark(suite_from_json(small_suite(), ""), o);
    if (res) *res = r;
    return o.out;
  }
};

TEST(BenchmarkSuite, EveryBadKeyIsNamed) {
  json j = small_suite();
  j["tasks"][0]["horizn"] = 4;
  EXPECT_NE(design_error_of(j).find("tasks.0.horizn"), std::string::npos) << design_error_of(j);
  j = small_suite();
  j["tasks"][1]["name"] = "overall";
  EXPECT_NE(design_error_of(j).find("tasks.1.name"), std::string::npos);
  j = small_suite();
  j["profiles"].erase("full");
  EXPECT_NE(design_error_of(j).find("profiles.full"), std::string::npos);
  j = small_suite();
  j["controllers"][1]["parameters"][0]["low"] = -1;
  EXPECT_NE(design_error_of(j).find("controllers.1.parameters.0.low"), std::string::npos) << design_error_of(j);
  j = small_suite();
  j["tasks"][0]["variables"] = {{{"key", "controller.lambda1"}, {"distribution", "uniform"}, {"low", 1}, {"high", 2}}};
  EXPECT_NE(design_error_of(j).find("tasks.0.variables"), std::string::npos);
  j = small_suite();
  j["optimizer"]["budget"] = 5;
  EXPECT_NE(design_error_of(j).find("optimizer.budget"), std::string::npos);
  SuiteOverrides medium;
  medium.profile = "medium";
  EXPECT_NE(design_error_of(small_suite(), medium).find("--profile"), std::string::npos);
}

// Family (baselines x (tasks + overall)) = 1 x 3; the smallest Holm p at n pairs is
// 3 x 2 / 2^n, below 0.05 from n = 7 (2^7 = 128 > 120) on.
TEST(BenchmarkSuite, DesignCheckRefusesAFamilyThatCannotConclude) {
  SuiteOverrides six;
  six.heldout = 6;
  const std::string m = design_error_of(small_suite(), six);
  EXPECT_NE(m.find("profiles.quick.heldout"), std::string::npos) << m;
  EXPECT_NE(m.find("at least 7"), std::string::npos) << m;
  EXPECT_NE(m.find("statistics.alpha"), std::string::npos) << m;
  const Suite s6 = suite_from_json(small_suite(), "", six);
  EXPECT_DOUBLE_EQ(check_design(s6, true), 3.0 * 2.0 / 64.0);  // --force: runs, reports the p
  EXPECT_DOUBLE_EQ(check_design(suite_from_json(small_suite(), ""), false), 3.0 * 2.0 / 128.0);
}

TEST(BenchmarkSuite, HeldOutDrawsAreNeverTrainingDraws) {
  const Suite s = suite_from_json(small_suite(), "");
  for (const auto& t : s.tasks) {
    ASSERT_EQ(t.train.size(), 1u);
    ASSERT_EQ(t.heldout.size(), 7u);
    for (const auto& h : t.heldout) {
      EXPECT_NE(h.seed, t.train[0].seed);
      EXPECT_NE(h.scenario.dump(), t.train[0].scenario.dump());
    }
  }
  // Without variables every draw runs the same scenario but for its seed, and nothing in these
  // scenarios (deterministic disturbances, no current, no noise) reads the seed: the held-out
  // draws would be copies of the training draw (tests/benchmark_defects_test.cpp has the rest).
  json j = small_suite();
  j.erase("variables");
  j["tasks"][0].erase("variables");
  EXPECT_NE(design_error_of(j).find("held-out draws equal training draws"), std::string::npos) << design_error_of(j);
}

TEST_F(BenchmarkEngineTest, FilesOfTheRunStages) {
  const std::string dir = run("a", 1);
  const json design = load_json_file(dir + "/design.json");
  EXPECT_EQ(design["proposed"], "binn_ntsm");
  EXPECT_EQ(design["family"]["size"], 3);
  EXPECT_EQ(design["tuning_seeds"], json({5, 6}));
  EXPECT_DOUBLE_EQ(design["smallest_attainable_adjusted_p"].get<double>(), 6.0 / 128.0);
  EXPECT_FALSE(design["forced"].get<bool>());
  const auto rows = test::lines(test::slurp(dir + "/per_draw.csv"));
  // header + tasks x (train + heldout) x controllers x seeds
  ASSERT_EQ(rows.size(), 1u + 2u * 8u * 2u * 2u);
  const auto head = test::fields(rows[0]);
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < head.size(); ++i) col[head[i]] = i;
  for (const auto& def : metric_schema())
    if (def.deterministic) {
      EXPECT_TRUE(col.count(def.name)) << def.name;
    }
  EXPECT_FALSE(col.count("wall_seconds"));

  // The chosen seed's training score, recomputed from the training rows: the mean per task,
  // then the weighted mean (weights 1 and 2), equals tuning.json's train_score.
  const json tuning = load_json_file(dir + "/tuning.json");
  for (const char* c : {"binn_ntsm", "smc"}) {
    const json& e = tuning["controllers"][c];
    for (const auto& sd : e["seeds"]) {
      std::map<std::string, std::pair<double, int>> per;
      for (std::size_t i = 1; i < rows.size(); ++i) {
        const auto f = test::fields(rows[i]);
        if (f[col["controller"]] == c && f[col["split"]] == "train" && f[col["tuning_seed"]] == sd["seed"].dump()) {
          per[f[col["task"]]].first += std::stod(f[col["score"]]);
          per[f[col["task"]]].second += 1;
        }
      }
      const double want = (per["straight"].first / per["straight"].second + 2 * per["circle"].first / per["circle"].second) / 3;
      EXPECT_NEAR(sd["train_score"].get<double>(), want, 1e-12 * std::fabs(want)) << c;
      EXPECT_TRUE(fs::exists(dir + "/" + sd["history"].get<std::string>()));
    }
    EXPECT_TRUE(fs::exists(dir + "/tuned/" + std::string(c) + "/straight.json"));
    EXPECT_TRUE(fs::exists(dir + "/tuned/" + std::string(c) + "/seed1.json"));
    EXPECT_TRUE(fs::exists(dir + "/tracks/circle/" + std::string(c) + ".csv"));
  }
  // The start of the proposed controller on the first task is its normaliser's own run: each
  // term scores its weight (m / mean(m) = 1 on the one training draw), 1 + 0.1.
  const auto hist = test::lines(test::slurp(dir + "/tuning/binn_ntsm/seed0.csv"));
  const auto hh = test::fields(hist[0]);
  std::size_t ts = 0;
  for (std::size_t i = 0; i < hh.size(); ++i)
    if (hh[i] == "task_straight") ts = i;
  ASSERT_GT(ts, 0u);
  EXPECT_NEAR(std::stod(test::fields(hist[1])[ts]), 1.1, 1e-12);
}

TEST_F(BenchmarkEngineTest, SameBytesAtOneAndTwoThreads) {
  const std::string a = run("a", 1), b = run("b", 2);
  for (const char* f : {"design.json", "tuning.json", "per_draw.csv", "tuning/smc/seed1.csv", "tuned/smc/circle.json"})
    EXPECT_EQ(test::slurp(a + "/" + f), test::slurp(b + "/" + f)) << f;
}

TEST_F(BenchmarkEngineTest, ResumeReplaysEveryStage) {
  BenchmarkResult r;
  const std::string a = run("a", 2, false, &r);
  EXPECT_GT(r.runs, 0);
  const std::string per_draw = test::slurp(a + "/per_draw.csv");
  run("a", 2, true, &r);  // everything from the files: no simulation
  EXPECT_EQ(r.runs, 0);
  EXPECT_EQ(test::slurp(a + "/per_draw.csv"), per_draw);
  // A lost block of rows and a journal cut after its start: simulated again, the same bytes.
  fs::remove(a + "/rows/smc/seed1.csv");
  const auto j = test::lines(test::slurp(a + "/tuning/binn_ntsm/seed0.journal.csv"));
  {
    std::ofstream out(a + "/tuning/binn_ntsm/seed0.journal.csv", std::ios::trunc);
    out << j[0] << "\n" << j[1] << "\n" << j[2].substr(0, 10);  // a torn last row
  }
  run("a", 2, true, &r);
  EXPECT_GT(r.runs, 0);
  EXPECT_EQ(test::slurp(a + "/per_draw.csv"), per_draw);
  // Another suite (another seed) is refused on --resume.
  BenchmarkOptions o;
  o.out = a;
  o.resume = true;
  o.analysis = false;
  SuiteOverrides other;
  other.seed = 9;
  EXPECT_THROW(run_benchmark(suite_from_json(small_suite(), "", other), o), InputError);
}

TEST_F(BenchmarkEngineTest, CliRefusesAnInconclusiveDesignAndForceRunsIt) {
  const std::string suite = (root_ / "suite.json").string();
  {
    std::ofstream(suite) << small_suite().dump(2);
  }
  const std::string out = (root_ / "out").string();
  auto r = run_cli({"benchmark", suite, "--out", out, "--heldout", "6", "--no-figures"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("heldout"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  r = run_cli({"benchmark", suite, "--out", out, "--heldout", "6", "--force", "--no-figures", "--threads", "2"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(load_json_file(out + "/design.json")["forced"].get<bool>());
}


// A diverged draw is a score, not a crash: with a divergence bound the vessel exceeds at once,
// every draw of the task diverges and scores P (1 + unfinished fraction) with status diverged.
TEST_F(BenchmarkEngineTest, DivergedDrawsAreScores) {
  json j = small_suite();
  j["tasks"][1]["set"] = {{"simulation.divergence_bound", 1.0}};
  BenchmarkOptions o;
  o.out = (root_ / "div").string();
  o.analysis = false;
  run_benchmark(suite_from_json(j, "", {}), o);
  const auto rows = test::lines(test::slurp(o.out + "/per_draw.csv"));
  const auto head = test::fields(rows[0]);
  std::size_t score = 0;
  for (std::size_t i = 0; i < head.size(); ++i)
    if (head[i] == "score") score = i;
  int diverged = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto f = test::fields(rows[i]);
    if (f[0] != "circle") continue;
    EXPECT_EQ(rows[i].substr(rows[i].rfind(',') + 1), "diverged");
    const double sc = std::stod(f[score]);
    EXPECT_GE(sc, 1000.0);  // P = 1000 (the default divergence_penalty)
    EXPECT_LE(sc, 2000.0);
    ++diverged;
  }
  EXPECT_EQ(diverged, 8 * 2 * 2);
}

}  // namespace
}  // namespace usv
