// The statistics stage of `usvbench benchmark` (experiments/benchmark/analysis.hpp), its
// outputs: same inputs give the same bytes; malformed inputs and failed writes leave nothing
// behind; figures are drawn and the folder is a benchmark; an unfinished folder is claimed.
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

TEST_F(BenchmarkAnalysis, SameInputsGiveTheSameBytes) {
  SyntheticBenchmark b;
  b.score = [](int t, int c, int s, int i) { return crn(t, c, s, i, 0.2 * c); };
  const std::string d1 = run(b, "one"), d2 = run(b, "two");
  for (const char* f : {"leaderboard.json", "leaderboard.csv", "verdicts.json", "report.md", "report.html"}) {
    const std::string a = slurp(d1 + "/" + f);
    EXPECT_FALSE(a.empty()) << f;
    // The report names its folder in the redraw command; the rest is identical.
    std::string b2 = slurp(d2 + "/" + f);
    for (std::size_t p; (p = b2.find(d2)) != std::string::npos;) b2.replace(p, d2.size(), d1);
    EXPECT_EQ(a, b2) << f;
  }
  const std::string report = slurp(d1 + "/report.md");
  EXPECT_NE(report.find("--no-figures"), std::string::npos);
  EXPECT_NE(report.find("<!-- usvbench:figures -->"), std::string::npos);
}

TEST_F(BenchmarkAnalysis, MalformedInputsNameFileAndKeyAndWriteNothing) {
  SyntheticBenchmark b;
  const fs::path d = root_ / "bad";
  auto expect_error = [&](const std::string& file, const std::string& from, const std::string& to,
                          const std::string& needle) {
    fs::remove_all(d);
    b.write(d);
    std::string text = slurp((d / file).string());
    const std::size_t p = text.find(from);
    ASSERT_NE(p, std::string::npos) << from;
    text.replace(p, from.size(), to);
    std::ofstream(d / file, std::ios::trunc) << text;
    try {
      write_benchmark_analysis(d.string(), {false});
      ADD_FAILURE() << "no error for " << needle;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(d / "leaderboard.json"));
    EXPECT_FALSE(fs::exists(d / "verdicts.json"));
  };
  expect_error("per_draw.csv", "heldout,0,1000,binn_ntsm,1,1", "heldout,0,1000,binn_ntsm,1,x", "score");
  expect_error("per_draw.csv", "heldout,3,1003,smc,2,", "heldout,3,1003,smc,9,", "tuning_seed");
  expect_error("per_draw.csv", "heldout,5,1005,smc,2,", "heldout,4,1005,smc,2,", "draw");  // a duplicate, and draw 5 missing
  expect_error("per_draw.csv", ",status", ",state", "status");
  expect_error("design.json", "\"alpha\": 0.05", "\"alpha\": 5", "alpha");
  expect_error("design.json", "\"size\": 6", "\"size\": 7", "family.size");
  expect_error("tuning.json", "\"chosen_seed\": 1", "\"chosen_seed\": 3", "chosen_seed");
}

TEST_F(BenchmarkAnalysis, AFailedWriteLeavesNoFileBehind) {
  SyntheticBenchmark b;
  const fs::path d = root_ / "full";
  b.write(d);
  test_hooks::fail_nth_write(2);
  EXPECT_THROW(write_benchmark_analysis(d.string(), {false}), IoError);
  test_hooks::fail_nth_write(0);
  for (const auto& e : fs::directory_iterator(d)) {
    const std::string n = e.path().filename().string();
    EXPECT_TRUE(n == "design.json" || n == "tuning.json" || n == "per_draw.csv") << n;
  }
}

TEST_F(BenchmarkAnalysis, FiguresAreDrawnAndTheFolderIsABenchmark) {
  SyntheticBenchmark b;
  b.score = [](int t, int c, int s, int i) { return crn(t, c, s, i, 0.3 * c); };
  const fs::path d = root_ / "figs";
  b.write(d);
  fs::create_directories(d / "tuned" / "smc");
  std::ofstream(d / "tuned" / "smc" / "history_seed1.csv") << "evaluation,objective\n1,3\n2,2.5\n3,2.7\n";
  fs::create_directories(d / "tracks" / "straight");
  std::ofstream(d / "tracks" / "straight" / "smc.csv") << "t,x,y,x_d,y_d\n0,0,0,0,1\n1,1,1,1,1\n";
  EXPECT_EQ(detect_result_kind(d.string()), ResultKind::benchmark);
  write_benchmark_analysis(d.string(), {true});
  for (const char* f : {"scores.png", "rank_probabilities.png", "convergence.png", "tracking.png"})
    EXPECT_TRUE(fs::exists(d / "figures" / f)) << f;
  const std::string html = slurp((d / "report.html").string());
  EXPECT_NE(html.find("figures/scores.png"), std::string::npos);
  EXPECT_EQ(html.find("not drawn"), std::string::npos);
}

TEST_F(BenchmarkAnalysis, AnUnfinishedBenchmarkFolderIsClaimed) {
  std::ofstream(root_ / "design.json") << "{}";
  const auto k = claimed_result_kind(root_.string());
  ASSERT_TRUE(k.has_value());
  EXPECT_EQ(k->kind, ResultKind::benchmark);
  EXPECT_FALSE(k->finished);
  EXPECT_THROW(refuse_other_results(root_.string(), ResultKind::montecarlo), InputError);
  EXPECT_NO_THROW(refuse_other_results(root_.string(), ResultKind::benchmark));
}

}  // namespace
}  // namespace usv::test
