// Monte Carlo sweeps: bit-identity across thread counts, resume after an
// interruption, shard + merge, per-run seeds, common random numbers, and the
// sweep file's error messages.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <fstream>
#include <sstream>

#include <sys/resource.h>
#include <unistd.h>

#include "analysis/metric_schema.hpp"
#include "experiments/montecarlo/montecarlo.hpp"
#include "experiments/exec/task_pool.hpp"
#include "experiments/sim/scenario.hpp"
#include "montecarlo_util.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

namespace fs = std::filesystem;

using test::slurp;
using test::fresh_dir;
using test::small_sweep_file;
using test::options;

TEST(MonteCarlo, SameSeedGivesTheSameBytesAtOneAndTwoThreads) {
  const std::string sweep = small_sweep_file();
  const std::string a = fresh_dir("t1"), b = fresh_dir("t2");
  const auto ra = montecarlo(options(sweep, a, 1));
  const auto rb = montecarlo(options(sweep, b, 2));
  ASSERT_TRUE(ra.finalized);
  ASSERT_TRUE(rb.finalized);
  EXPECT_EQ(ra.tasks_total, 12);
  const std::string csv = slurp(a + "/runs.csv");
  EXPECT_EQ(csv, slurp(b + "/runs.csv"));
  for (const char* f : {"summary.json", "summary.csv", "paired.json", "paired.csv"})
    EXPECT_EQ(slurp(a + "/" + f), slurp(b + "/" + f)) << f;
  EXPECT_NE(slurp(a + "/paired.csv").find("wilcoxon_p_holm"), std::string::npos);
  // 12 rows + header, sorted by run then configuration.
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 13);
  EXPECT_NE(csv.find("\n0,binn_ntsm,"), std::string::npos);
  EXPECT_LT(csv.find("\n0,smc,"), csv.find("\n1,binn_ntsm,"));
}

TEST(MonteCarlo, ADifferentMasterSeedChangesTheDraws) {
  const std::string sweep = small_sweep_file();
  const std::string a = fresh_dir("s1"), b = fresh_dir("s2");
  auto oa = options(sweep, a, 2), ob = options(sweep, b, 2);
  ob.seed = 99;
  montecarlo(oa);
  montecarlo(ob);
  EXPECT_NE(slurp(a + "/runs.csv"), slurp(b + "/runs.csv"));
}

TEST(MonteCarlo, ResumeAfterAnInterruptionEqualsTheUninterruptedSweep) {
  const std::string sweep = small_sweep_file();
  const std::string full = fresh_dir("full"), cut = fresh_dir("cut");
  montecarlo(options(sweep, full, 2));
  auto o = options(sweep, cut, 2);
  o.max_tasks = 5;  // the interruption
  const auto partial = montecarlo(o);
  EXPECT_FALSE(partial.finalized);
  EXPECT_EQ(partial.tasks_done, 5);
  EXPECT_FALSE(fs::exists(cut + "/runs.csv"));
  // A kill in the middle of a write leaves a torn last line: resume must drop it.
  { std::ofstream(cut + "/runs.journal.csv", std::ios::app) << "3,smc,1234,0,,"; }
  // Without --resume the folder is refused, naming the way out.
  auto again = options(sweep, cut, 2);
  EXPECT_THROW(montecarlo(again), InputError);
  again.resume = true;
  const auto r = montecarlo(again);
  EXPECT_TRUE(r.finalized);
  EXPECT_EQ(r.tasks_run, 7);
  EXPECT_EQ(slurp(cut + "/runs.csv"), slurp(full + "/runs.csv"));
  EXPECT_EQ(slurp(cut + "/summary.json"), slurp(full + "/summary.json"));
}

TEST(MonteCarlo, ResumeFromAJournalInAnyOrderWritesTheSameSortedFiles) {
  // runs.csv is written from the journal on disk by byte offsets: rows in reverse
  // completion order, and a task journalled twice (its first row counts), change nothing.
  const std::string sweep = small_sweep_file();
  const std::string full = fresh_dir("order_full"), cut = fresh_dir("order_cut");
  montecarlo(options(sweep, full, 2));
  auto o = options(sweep, cut, 1);
  o.max_tasks = 9;
  montecarlo(o);
  std::vector<std::string> l = test::lines(slurp(cut + "/runs.journal.csv"));
  ASSERT_EQ(l.size(), 10u);
  std::reverse(l.begin() + 1, l.end());
  l.push_back(l[1]);
  std::string text;
  for (const auto& x : l) text += x + "\n";
  { std::ofstream(cut + "/runs.journal.csv", std::ios::binary | std::ios::trunc) << text; }
  o.max_tasks = -1;
  o.resume = true;
  const auto r = montecarlo(o);
  EXPECT_TRUE(r.finalized);
  EXPECT_EQ(r.tasks_run, 3);
  EXPECT_EQ(r.tasks_done, 12);
  for (const char* f : {"runs.csv", "summary.json", "summary.csv", "paired.json", "paired.csv", "report.md"})
    EXPECT_EQ(slurp(cut + "/" + f), slurp(full + "/" + f)) << f;
  // A row of another shard's run in a shard's journal is refused, naming the line.
  const std::string sh = fresh_dir("order_shard");
  auto os = options(sweep, sh, 1);
  os.shard_k = 1;
  os.shard_n = 2;
  os.max_tasks = 1;
  montecarlo(os);
  { std::ofstream(sh + "/runs.journal.csv", std::ios::app) << test::lines(slurp(full + "/runs.csv"))[3] << "\n"; }
  os.resume = true;
  try {
    montecarlo(os);
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("runs.journal.csv:3: run 1 does not belong to shard 1/2"), std::string::npos)
        << e.what();
  }
}

std::uint64_t ref_mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
std::uint64_t ref_run_seed(std::uint64_t master, std::uint64_t run) {
  const std::uint64_t G = 0x9e3779b97f4a7c15ULL, C = 0x632be59bd9b4e019ULL;
  std::uint64_t h = 0xcbf29ce484222325ULL;  // FNV-1a offset basis
  for (const char* p = "montecarlo-run"; *p; ++p) h = (h ^ static_cast<unsigned char>(*p)) * 0x100000001b3ULL;
  return ref_mix(ref_mix(master + G) ^ ref_mix((h + run) * G + C));
}

TEST(MonteCarlo, RunSeedsFollowTheDocumentedSplitMix64Derivation) {
  // The finaliser is SplitMix64's: its first output from state 0 is Vigna's
  // published 0xe220a8397b1dcdaf (splitmix64.c).
  EXPECT_EQ(ref_mix(0x9e3779b97f4a7c15ULL), 0xe220a8397b1dcdafULL);
  std::set<std::uint64_t> seen;
  for (std::uint64_t master : {0ULL, 1ULL, 7ULL, 0xffffffffffffffffULL})
    for (long i = 0; i < 200; ++i) {
      const std::uint64_t s = run_seed(master, i);
      EXPECT_EQ(s, ref_run_seed(master, static_cast<std::uint64_t>(i))) << master << " " << i;
      seen.insert(s);
    }
  EXPECT_EQ(seen.size(), 800u);  // distinct across runs and master seeds
  // and the seed lands in runs.csv and in the scenario of the run
  const Sweep s = load_sweep(small_sweep_file());
  EXPECT_EQ(draw_run(s, 3).seed, ref_run_seed(s.seed, 3));
  EXPECT_EQ(draw_run(s, 3).scenario["simulation"]["seed"].get<std::uint64_t>(), ref_run_seed(s.seed, 3));
}

// The figure step starts python with an argument vector: an output folder
// whose name a shell would execute (quotes, spaces, $(...), `...`, a newline)
// is only a name. Before, `montecarlo --out 'x$(touch /tmp/pwned)'` ran touch.
TEST(MonteCarlo, FigureStepDoesNotPassTheOutputFolderThroughAShell) {
  json s = load_json_file(small_sweep_file());
  s["runs"] = 2;
  const std::string root = fresh_dir("inject");
  fs::create_directories(root);
  const std::string sweep = root + "/sweep.json";
  std::ofstream(sweep) << s.dump(2);
  const std::string marker = root + "/pwned";
  const std::string out = root + "/a \"b\" 'c' $(touch " + marker + ") `touch " + marker + "2`\nd; touch " + marker + "3";
  auto o = options(sweep, out, 2);
  o.figures = true;
  const auto r = montecarlo(o);
  EXPECT_TRUE(r.finalized);
  EXPECT_FALSE(fs::exists(marker));
  EXPECT_FALSE(fs::exists(marker + "2"));
  EXPECT_FALSE(fs::exists(marker + "3"));
  EXPECT_TRUE(fs::exists(out + "/figures/boxplots.png"));
  EXPECT_TRUE(fs::exists(out + "/figures/ecdf.png"));
  EXPECT_NE(slurp(out + "/report.md").find("figures/ecdf.png"), std::string::npos);
}

TEST(MonteCarlo, ThreadCountIsValidated) {
  const std::string sweep = small_sweep_file();
  for (int bad : {-1, kMaxThreads + 1}) {
    const std::string dir = fresh_dir("threads" + std::to_string(bad));
    EXPECT_THROW(montecarlo(options(sweep, dir, bad)), InputError) << bad;
    EXPECT_FALSE(fs::exists(dir + "/runs.journal.csv")) << "nothing written for a bad --threads";
  }
}

TEST(MonteCarlo, StatisticsOptionsOfTheSweepFile) {
  json s = load_json_file(test::source_path("sweeps/paper_straight_mc.json"));
  s["statistics"] = {{"bootstrap", {{"resamples", 500}, {"level", 0.9}}}};
  const Sweep sw = sweep_from_json(s, test::source_path("sweeps"));
  EXPECT_EQ(sw.bootstrap.resamples, 500);
  EXPECT_EQ(sw.bootstrap.level, 0.9);
  auto expect_error = [&](const json& st, const std::string& needle) {
    json t = s;
    t["statistics"] = st;
    try {
      sweep_from_json(t, test::source_path("sweeps"));
      ADD_FAILURE() << "no error for " << needle;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_error({{"bootstrap", {{"resamples", 0}}}}, "statistics.bootstrap.resamples");
  expect_error({{"bootstrap", {{"level", 1.0}}}}, "statistics.bootstrap.level");
  expect_error({{"bootstrap", {{"samples", 10}}}}, "statistics.bootstrap.samples");
  expect_error({{"bootstrapp", json::object()}}, "statistics.bootstrapp");
  expect_error(json::array(), "statistics");
}

TEST(MonteCarlo, EveryConfigurationOfARunSeesTheSameDraws) {
  const Sweep s = load_sweep(small_sweep_file());
  const RunDraw d = draw_run(s, 2);
  const json a = configured_scenario(s, d, 0), b = configured_scenario(s, d, 1);
  for (const char* sec : {"disturbance", "initial", "model_error", "vessel", "reference"}) EXPECT_EQ(a[sec], b[sec]) << sec;
  EXPECT_EQ(a["simulation"]["seed"], b["simulation"]["seed"]);
  EXPECT_NE(a["controller"], b["controller"]);
  // Drawn values land where the sweep says and stay in their ranges.
  for (const auto& k : {"m11", "d33"}) {
    const double e = a["model_error"][k].get<double>();
    EXPECT_GE(e, -0.2);
    EXPECT_LT(e, 0.2);
  }
}

TEST(MonteCarlo, ReplayOfOneRunReproducesItsMetricsRow) {
  const std::string sweep = small_sweep_file();
  const std::string dir = fresh_dir("replay");
  montecarlo(options(sweep, dir, 2));
  replay_run(dir, 4, "smc");
  ASSERT_TRUE(fs::exists(dir + "/replay/run_4/smc/trajectory.csv"));
  const json m = load_json_file(dir + "/replay/run_4/smc/metrics.json");
  const std::string csv = slurp(dir + "/runs.csv");
  const auto pos = csv.find("\n4,smc,");
  ASSERT_NE(pos, std::string::npos);
  const std::string row = csv.substr(pos + 1, csv.find('\n', pos + 1) - pos - 1);
  EXPECT_NE(row.find(format_number(m[metric_name(Metric::iae)].get<double>())), std::string::npos) << row;
}

TEST(MonteCarlo, BadSweepFilesNameTheKey) {
  auto expect_error = [](json s, const std::string& needle) {
    try {
      sweep_from_json(s, test::source_path("sweeps"));
      ADD_FAILURE() << "no error for " << needle;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  const json good = load_json_file(test::source_path("sweeps/paper_straight_mc.json"));
  json s = good;
  s["configurations"][1]["controller"] = {{"type", "pid"}};
  expect_error(s, "configurations.1");
  s = good;
  s["variables"][0]["distribution"] = "cauchy";
  expect_error(s, "variables.0.distribution");
  s = good;
  s["runs"] = 0;
  expect_error(s, "runs");
  s = good;
  s["colour"] = "red";
  expect_error(s, "colour");
  s = good;
  s["variables"][4]["key"] = "model_error.m99";
  expect_error(s, "model_error.m99");
}

}  // namespace
}  // namespace usv
