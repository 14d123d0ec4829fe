// `usvbench bench`, end to end with the real binary: one small benchmark
// (a single control update, short minimum time) writes bench.json (Google
// Benchmark's JSON with the extended context), timing.csv, timing.md and the
// figure; a filter matching nothing exits 2 and writes nothing.
#include "test_paths.hpp"
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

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
