// usvbench-mpi with ranks started on different kinds of command (MPMD: one
// rank montecarlo or tune, which run over every rank and wait for every rank
// in the set-up check; the other list, simulate or --help, which run on rank 0
// only): the job ends with exit 2 on every rank and a message naming the rank
// and its command, nothing written, in either order of the ranks. Each job
// runs under `timeout`: a hang fails the test (exit 124) instead of blocking it.
#include "test_paths.hpp"
#include <gtest/gtest.h>

#ifdef USVBENCH_HAVE_MPI

#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "analysis/metric_schema.hpp"
#include "core/json_file.hpp"
#include "temp_dir_test.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

namespace fs = std::filesystem;
using test::quote;

class MpiCommandKindTest : public test::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    json s = load_json_file(test::source_path("sweeps/paper_straight_mc.json"));
    json base = load_json_file(test::source_path("scenarios/paper_straight.json"));
    base["simulation"]["t_final"] = 2;
    s["base"] = base;
    s["runs"] = 2;
    s["configurations"] = json::array({s["configurations"][1]});
    std::ofstream(root_ / "sweep.json") << s.dump(2);
    const json t = {{"base", test::source_path("scenarios/paper_straight.json")},
                    {"set", {{"simulation.t_final", 2}}},
                    {"parameters", {{{"key", "controller.lambda1"}, {"low", 1e2}, {"high", 1e8}, {"scale", "log"}}}},
                    {"objective", {{"terms", {{{"metric", metric_name(Metric::itae)}, {"weight", 1.0}}}}}},
                    {"optimizer", {{"budget", 4}}}};
    std::ofstream(root_ / "tune.json") << t.dump(2);
  }
  // timeout 60 mpirun -n 1 usvbench-mpi A : -n 1 usvbench-mpi B; the exit code (124: the job hung).
  int mpmd(const std::vector<std::string>& a, const std::vector<std::string>& b) {
    std::string cmd = "cd " + quote(root_.string()) + " && CI=1 timeout -k 5 60 " + quote(USVBENCH_MPIRUN) +
                      " --allow-run-as-root --oversubscribe";
    for (int r = 0; r < 2; ++r) {
      cmd += std::string(r == 1 ? " :" : "") + " -n 1 " + quote(USVBENCH_MPI_BINARY);
      for (const auto& s : r == 0 ? a : b) cmd += " " + quote(s);
    }
    cmd += " >" + quote((root_ / "out.txt").string()) + " 2>" + quote((root_ / "err.txt").string()) + " </dev/null";
    const auto t0 = std::chrono::steady_clock::now();
    const int rc = std::system(cmd.c_str());
    seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    err_ = test::slurp((root_ / "err.txt").string());
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  }
  std::string out() const { return (root_ / "out").string(); }
  std::string err_;
  double seconds_ = 0;
};

TEST_F(MpiCommandKindTest, RanksOnADistributedAndARankZeroCommandEndWithExit2NamingTheRank) {
  const std::vector<std::string> mc = {"montecarlo", "sweep.json", "--out", out(), "--threads", "1", "--no-figures"};
  const std::vector<std::string> tn = {"tune", "tune.json", "--out", out(), "--threads", "1", "--no-figures"};
  const std::vector<std::string> sim = {"simulate", test::source_path("scenarios/paper_straight.json"), "--out",
                                        (root_ / "sim").string()};
  struct Case {
    std::vector<std::string> a, b;
    std::string needle;
  };
  const std::vector<Case> cases = {
      {mc, {"list"}, "rank 1 `list` (rank 0 only)"},
      {mc, {"montecarlo", "--help"}, "rank 1 `montecarlo --help` (rank 0 only)"},
      {{"list"}, mc, "rank 1 `montecarlo` (spread over the ranks)"},
      {tn, sim, "rank 1 `simulate` (rank 0 only)"},
      {sim, tn, "rank 1 `tune` (spread over the ranks)"},
  };
  for (const auto& c : cases) {
    EXPECT_EQ(mpmd(c.a, c.b), 2) << c.a[0] << " : " << c.b[0] << "\n" << err_;
    EXPECT_NE(err_.find("the ranks run different kinds of command"), std::string::npos) << err_;
    EXPECT_NE(err_.find(c.needle), std::string::npos) << c.needle << " in:\n" << err_;
    EXPECT_EQ(err_.find("MPI_ABORT"), std::string::npos) << err_;
    EXPECT_FALSE(fs::exists(out())) << "output folder created";
    EXPECT_FALSE(fs::exists(root_ / "sim")) << "simulate ran";
    EXPECT_LT(seconds_, 30) << "the job took " << seconds_ << " s";
  }
  // The same kind on both ranks still runs: list on rank 0 only, montecarlo over both.
  EXPECT_EQ(mpmd({"list"}, {"list"}), 0) << err_;
  EXPECT_EQ(mpmd(mc, mc), 0) << err_;
  EXPECT_TRUE(fs::exists(root_ / "out/summary.json")) << err_;
}

}  // namespace
}  // namespace usv

#endif  // USVBENCH_HAVE_MPI
