// `usvbench-mpi tune` (built when MPI is found): at 1, 2 and 3 ranks the short
// end-to-end tune (3 training scenarios, 8 s horizon) gives the history.csv of
// plain `usvbench tune` apart from the wall-time column and the same best.json
// bytes; only rank 0 writes; a job stopped after 11 evaluations at 2 ranks and
// resumed at 3 ends where an uninterrupted run ends.
#include "test_paths.hpp"
#include <gtest/gtest.h>

#ifdef USVBENCH_HAVE_MPI

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "analysis/metric_schema.hpp"
#include "core/params.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

namespace fs = std::filesystem;
using test::quote;
using test::without_wall;

class TuneMpiTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("usvbench_tune_mpi_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
    const json j = {{"base", test::source_path("scenarios/paper_straight.json")},
                    {"set", {{"simulation.t_final", 8}}},
                    {"parameters",
                     {{{"key", "controller.lambda1"}, {"low", 1e2}, {"high", 1e8}, {"scale", "log"}},
                      {{"key", "controller.lambda2"}, {"low", 1e2}, {"high", 1e9}, {"scale", "log"}}}},
                    {"objective",
                     {{"terms",
                       {{{"metric", metric_name(Metric::itae)}, {"weight", 1.0}},
                        {{"metric", metric_name(Metric::effort_tau_u)}, {"weight", 0.1}}}}}},
                    {"train",
                     {{"scenarios",
                       {{{"label", "a"}}, {{"label", "b"}, {"set", {{"initial.eta.0", -30}}}},
                        {{"label", "c"}, {"set", {{"initial.eta.1", 0}}}}}}}},
                    {"optimizer", {{"budget", 24}, {"seed", 3}}}};
    file_ = (root_ / "tune.json").string();
    std::ofstream(file_) << j.dump(2);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }
  // ranks 0: plain usvbench; else usvbench-mpi under mpirun -n ranks.
  int run(int ranks, const std::vector<std::string>& args) {
    std::string cmd = "CI=1 ";
    if (ranks > 0)
      cmd += quote(USVBENCH_MPIRUN) + " --allow-run-as-root --oversubscribe -n " + std::to_string(ranks) + " " +
             quote(USVBENCH_MPI_BINARY);
    else
      cmd += quote(USVBENCH_BINARY);
    for (const auto& a : args) cmd += " " + quote(a);
    cmd += " >" + quote((root_ / "out.txt").string()) + " 2>" + quote((root_ / "err.txt").string()) + " </dev/null";
    const int rc = std::system(cmd.c_str());
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  }
  std::string err() const { return test::slurp((root_ / "err.txt").string()); }
  fs::path root_;
  std::string file_;
};

TEST_F(TuneMpiTest, SameHistoryAndBestJsonAsOneProcessAtOneTwoThreeRanks) {
  const fs::path plain = root_ / "plain";
  ASSERT_EQ(run(0, {"tune", file_, "--out", plain.string(), "--threads", "1", "--no-figures"}), 0) << err();
  const std::string h = without_wall(test::slurp((plain / "history.csv").string()));
  const std::string best = test::slurp((plain / "best.json").string());
  for (int n : {1, 2, 3}) {
    const fs::path out = root_ / ("mpi" + std::to_string(n));
    std::vector<std::string> args = {"tune", file_, "--out", out.string(), "--threads", "1"};
    if (n != 2) args.push_back("--no-figures");
    ASSERT_EQ(run(n, args), 0) << n << " ranks: " << err();
    EXPECT_EQ(h, without_wall(test::slurp((out / "history.csv").string()))) << n << " ranks";
    EXPECT_EQ(best, test::slurp((out / "best.json").string())) << n << " ranks";
    EXPECT_TRUE(fs::exists(out / "summary.json"));
    EXPECT_TRUE(fs::exists(out / "report.md"));
    if (n == 2) {
      EXPECT_TRUE(fs::exists(out / "tracks/best/trajectory.csv"));
    }
    // only the writer wrote: no temporary or second journal left behind
    for (const auto& e : fs::recursive_directory_iterator(out)) {
      EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
    }
  }
}

TEST_F(TuneMpiTest, StoppedAtTwoRanksAndResumedAtThreeEndsLikeAnUninterruptedRun) {
  const fs::path plain = root_ / "plain", out = root_ / "resumed";
  ASSERT_EQ(run(0, {"tune", file_, "--out", plain.string(), "--threads", "1", "--no-figures"}), 0) << err();
  EXPECT_EQ(run(2, {"tune", file_, "--out", out.string(), "--threads", "1", "--no-figures", "--stop-after", "11"}), 4)
      << err();
  ASSERT_EQ(run(3, {"tune", file_, "--out", out.string(), "--threads", "1", "--no-figures", "--resume"}), 0) << err();
  EXPECT_NE(test::slurp((root_ / "out.txt").string()).find("(11 from the journal)"), std::string::npos);
  EXPECT_EQ(without_wall(test::slurp((plain / "history.csv").string())),
            without_wall(test::slurp((out / "history.csv").string())));
  EXPECT_EQ(test::slurp((plain / "best.json").string()), test::slurp((out / "best.json").string()));
}

}  // namespace
}  // namespace usv

#endif  // USVBENCH_HAVE_MPI
