// `usvbench bench`, end to end with the real binary: one small benchmark
// (a single control update, short minimum time) writes bench.json (Google
// Benchmark's JSON with the extended context), timing.csv, timing.md and the
// figure; a filter matching nothing exits 2 and writes nothing; bad
// pass-through flags and filters are refused before the folder exists.
#include "test_paths.hpp"
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include "test_util.hpp"

namespace usv {
namespace {

namespace fs = std::filesystem;
using test::quote;

class BenchCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("usvbench_bench_cli_" + std::to_string(::getpid()) + "_" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }
  int run(const std::vector<std::string>& args) {
    std::string cmd = "CI=1 " + quote(USVBENCH_BINARY);
    for (const auto& a : args) cmd += " " + quote(a);
    cmd += " >" + quote((root_ / "stdout.txt").string()) + " 2>" + quote((root_ / "stderr.txt").string()) +
           " </dev/null";
    const int rc = std::system(cmd.c_str());
    out_ = test::slurp((root_ / "stdout.txt").string());
    err_ = test::slurp((root_ / "stderr.txt").string());
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  }
  fs::path root_;
  std::string out_, err_;
};

#ifdef USVBENCH_HAVE_BENCHMARKS

TEST_F(BenchCliTest, OneControlUpdateBenchmarkWritesJsonCsvMarkdownAndFigure) {
  const fs::path out = root_ / "bench";
  ASSERT_EQ(run({"bench", "--out", out.string(), "--filter", "^control/binn_ntsm\\.binn/neso$", "--repetitions",
                 "2", "--benchmark_min_time=0.01"}),
            0)
      << err_;
  ASSERT_TRUE(fs::exists(out / "bench.json")) << out_ << err_;
  const json j = load_json_file((out / "bench.json").string());
  for (const char* k : {"cpu_model", "usvbench_build_type", "compiler", "compiler_flags", "git_commit", "num_cpus",
                        "date"})
    EXPECT_TRUE(j["context"].contains(k)) << k;
  EXPECT_FALSE(j["context"]["git_commit"].get<std::string>().empty());
  int iterations = 0;
  for (const auto& b : j["benchmarks"]) {
    EXPECT_EQ(b["run_name"], "control/binn_ntsm.binn/neso");
    if (b["run_type"] == "iteration") ++iterations;
  }
  EXPECT_EQ(iterations, 2);

  const std::string csv = test::slurp((out / "timing.csv").string());
  EXPECT_EQ(csv.rfind("benchmark,controller,derivatives,observer,kind,median_ns,min_ns,max_ns", 0), 0u) << csv;
  EXPECT_NE(csv.find("control/binn_ntsm.binn/neso,binn_ntsm,binn,neso,control,"), std::string::npos) << csv;
  const std::string md = test::slurp((out / "timing.md").string());
  EXPECT_NE(md.find("Control update"), std::string::npos) << md;
  EXPECT_NE(md.find("binn_ntsm.binn"), std::string::npos) << md;
  EXPECT_NE(md.find("1 ms / 10 ms"), std::string::npos) << md;
  EXPECT_TRUE(fs::exists(out / "figures" / "timing.png")) << err_;
  // Nothing left under a temporary name.
  for (const auto& e : fs::recursive_directory_iterator(out))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

TEST_F(BenchCliTest, FilterMatchingNothingExits2AndWritesNothing) {
  const fs::path out = root_ / "none";
  EXPECT_EQ(run({"bench", "--out", out.string(), "--filter", "^no_such_benchmark$", "--no-figures"}), 2) << err_;
  EXPECT_NE(err_.find("matches no benchmark"), std::string::npos) << err_;
  EXPECT_TRUE(!fs::exists(out) || fs::is_empty(out));
}

// Google Benchmark's Initialize ends the process with exit 0 on a bad format or time unit; its
// list mode wrote no JSON ("malformed JSON"); its regex backtracks exponentially on nested
// repetitions; an invalid regex gave its message and ours. Each: one message, exit 2 or 0, no folder.
TEST_F(BenchCliTest, PassThroughFlagsAndFiltersAreCheckedBeforeAnythingIsWritten) {
  const fs::path out = root_ / "b";
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{"--benchmark_format=garbage"}, {"--benchmark_time_unit=zz"},
        {"--benchmark_min_time=abc"}, {"--benchmark_list_tests=maybe"}, {"--benchmark_colour=auto"}}) {
    std::vector<std::string> args = {"bench", "--out", out.string(), "--no-figures"};
    args.insert(args.end(), bad.begin(), bad.end());
    EXPECT_EQ(run(args), 2) << bad[0] << ": " << err_;
    EXPECT_NE(err_.find(bad[0].substr(0, bad[0].find('='))), std::string::npos) << err_;
    EXPECT_FALSE(fs::exists(out)) << bad[0];
  }
  EXPECT_EQ(run({"bench", "--out", out.string(), "--filter", "^control/smc/", "--benchmark_list_tests=true"}), 0) << err_;
  EXPECT_NE(out_.find("control/smc/neso\n"), std::string::npos) << out_;
  EXPECT_EQ(out_.find("derivative/"), std::string::npos) << out_;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(run({"bench", "--out", out.string(), "--filter", "(", "--no-figures"}), 2) << err_;
  EXPECT_EQ(std::count(err_.begin(), err_.end(), '\n'), 1) << err_;
  EXPECT_NE(err_.find("--filter \"(\": not a valid"), std::string::npos) << err_;
  EXPECT_FALSE(fs::exists(out));
  // Exponential backtracking in the matcher: ended after 10 s instead of hanging.
  EXPECT_EQ(run({"bench", "--out", out.string(), "--filter", "^(([a-z/._:0-9A-Z-]+)+)+@$", "--no-figures"}), 2) << err_;
  EXPECT_NE(err_.find("matching took more than 10 s"), std::string::npos) << err_;
  EXPECT_FALSE(fs::exists(out));
  // A leading '-' selects what does not match, as in Google Benchmark.
  EXPECT_EQ(run({"bench", "--out", out.string(), "--filter", "-^(control|derivative|rk4_step|run|scaling)/",
                 "--benchmark_list_tests=true"}), 0) << err_;
  EXPECT_EQ(out_.rfind("montecarlo/", 0), 0u) << out_;
  EXPECT_EQ(out_.find("control/"), std::string::npos) << out_;
}

TEST_F(BenchCliTest, UnknownExtraArgumentExits2) {
  EXPECT_EQ(run({"bench", "--out", (root_ / "x").string(), "--frobnicate"}), 2) << err_;
  EXPECT_NE(err_.find("--frobnicate"), std::string::npos) << err_;
}

#endif

TEST_F(BenchCliTest, HelpDocumentsTheOptions) {
  ASSERT_EQ(run({"bench", "--help"}), 0) << err_;
  for (const char* k : {"--out", "--filter", "--repetitions", "--benchmark_min_time", "timing.csv", "instruction"})
    EXPECT_NE(out_.find(k), std::string::npos) << k << "\n" << out_;
}

}  // namespace
}  // namespace usv
