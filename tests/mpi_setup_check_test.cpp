// usvbench-mpi refuses ranks started with different set-ups before anything
// is written (MPMD: `mpirun -n 1 A : -n 1 B`): a different --seed, --set,
// --budget or --stop-after, a sweep file of other content at the same path
// (each rank in its own working folder), a bad option or a missing file on
// one rank: exit 2, a message naming rank 1 and the item, no output folder,
// and no rank left waiting. Both ranks with --stop-after: exit 4 with every
// output of rank 0 written.
#include "test_paths.hpp"
#include <gtest/gtest.h>

#ifdef USVBENCH_HAVE_MPI

#include <sys/wait.h>
#include <unistd.h>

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

class MpiSetupTest : public test::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    for (const char* d : {"a", "b"}) fs::create_directories(root_ / d);
    write_sweep(root_ / "a/sweep.json", 0.2);
    write_sweep(root_ / "b/sweep.json", 0.3);  // same path relative to each rank's folder, other content
    const json t = {{"base", test::source_path("scenarios/paper_straight.json")},
                    {"set", {{"simulation.t_final", 3}}},
                    {"parameters", {{{"key", "controller.lambda1"}, {"low", 1e2}, {"high", 1e8}, {"scale", "log"}}}},
                    {"objective", {{"terms", {{{"metric", metric_name(Metric::itae)}, {"weight", 1.0}}}}}},
                    {"train", {{"sweep", "sweep.json"}, {"seed", 1}, {"draws", 2}}},
                    {"optimizer", {{"budget", 6}, {"seed", 3}}}};
    for (const char* d : {"a", "b"}) std::ofstream(root_ / d / "tune.json") << t.dump(2);
  }
  void write_sweep(const fs::path& p, double model_error) const {
    json s = load_json_file(test::source_path("sweeps/paper_straight_mc.json"));
    json base = load_json_file(test::source_path("scenarios/paper_straight.json"));
    base["simulation"]["t_final"] = 3;
    s["base"] = base;
    s["runs"] = 4;
    s["configurations"] = json::array({s["configurations"][1]});
    s["variables"] = {{{"key", "model_error.m11"}, {"distribution", "uniform"}, {"low", -model_error}, {"high", model_error}}};
    std::ofstream(p) << s.dump(2);
  }
  // mpirun -n 1 (in root_/a) usvbench-mpi A : -n 1 (in root_/b) usvbench-mpi B; the exit code.
  int mpmd(const std::vector<std::string>& a, const std::vector<std::string>& b) {
    std::string cmd = "CI=1 " + quote(USVBENCH_MPIRUN) + " --allow-run-as-root --oversubscribe";
    const std::pair<const char*, const std::vector<std::string>*> apps[] = {{"a", &a}, {"b", &b}};
    for (const auto& [dir, args] : apps) {
      cmd += std::string(dir[0] == 'b' ? " :" : "") + " -n 1 -wdir " + quote((root_ / dir).string()) + " " +
             quote(USVBENCH_MPI_BINARY);
      for (const auto& s : *args) cmd += " " + quote(s);
    }
    cmd += " >" + quote((root_ / "out.txt").string()) + " 2>" + quote((root_ / "err.txt").string()) + " </dev/null";
    const int rc = std::system(cmd.c_str());
    err_ = test::slurp((root_ / "err.txt").string());
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  }
  std::string out() const { return (root_ / "out").string(); }
  void expect_refused(const std::vector<std::string>& a, const std::vector<std::string>& b,
                      const std::vector<std::string>& needles) {
    EXPECT_EQ(mpmd(a, b), 2) << err_;
    for (const auto& n : needles) EXPECT_NE(err_.find(n), std::string::npos) << n << " in:\n" << err_;
    EXPECT_EQ(err_.find("MPI_ABORT"), std::string::npos) << err_;
    EXPECT_FALSE(fs::exists(out())) << "output folder created";
    fs::remove_all(out());
  }
  std::string err_;
};

TEST_F(MpiSetupTest, MonteCarloRanksWithAnotherSeedOrSweepContentOrABadOptionAreRefused) {
  const std::vector<std::string> mc = {"montecarlo", "sweep.json", "--out", out(), "--threads", "1", "--no-figures"};
  auto with = [&](std::vector<std::string> v, std::vector<std::string> more) {
    v.insert(v.end(), more.begin(), more.end());
    return v;
  };
  // Rank 0 reads a/sweep.json, rank 1 b/sweep.json: refused on the content of the file.
  expect_refused(mc, mc, {"rank 1 differs from rank 0 in the content of sweep.json"});
  fs::copy_file(root_ / "a/sweep.json", root_ / "b/sweep.json", fs::copy_options::overwrite_existing);
  expect_refused(with(mc, {"--seed", "1"}), with(mc, {"--seed", "2"}), {"rank 1 differs from rank 0 in --seed", "\"1\"", "\"2\""});
  expect_refused(mc, with(mc, {"--stop-after", "2"}), {"rank 1 differs from rank 0 in --stop-after"});
  // A bad option or a missing file on rank 1: rank 0 creates nothing and names rank 1's error.
  expect_refused(mc, {"montecarlo", "sweep.json", "--out", out(), "--threads", "abc"},
                 {"rank 1 could not start (exit 2): --threads"});
  expect_refused(mc, {"montecarlo", "nosuch.json", "--out", out(), "--threads", "1", "--no-figures"},
                 {"rank 1 could not start (exit 2)", "nosuch.json"});
  // The same set-up: runs (the threads may differ per rank).
  EXPECT_EQ(mpmd(mc, {"montecarlo", "sweep.json", "--out", out(), "--threads", "2", "--no-figures"}), 0) << err_;
  EXPECT_TRUE(fs::exists(root_ / "out/summary.json"));
}

TEST_F(MpiSetupTest, TuneRanksWithAnotherSetBudgetOrReferencedSweepAreRefused) {
  const std::vector<std::string> tn = {"tune", "tune.json", "--out", out(), "--threads", "1", "--no-figures"};
  auto with = [&](std::vector<std::string> more) {
    std::vector<std::string> v = tn;
    v.insert(v.end(), more.begin(), more.end());
    return v;
  };
  // The tune files are equal; the sweep they name is not.
  expect_refused(tn, tn, {"rank 1 differs from rank 0 in the resolved train"});
  fs::copy_file(root_ / "a/sweep.json", root_ / "b/sweep.json", fs::copy_options::overwrite_existing);
  expect_refused(with({"--set", "controller.lambda2=2e4"}), with({"--set", "controller.lambda2=3e4"}),
                 {"rank 1 differs from rank 0 in --set"});
  expect_refused(with({"--budget", "4"}), with({"--budget", "5"}), {"rank 1 differs from rank 0 in --budget"});
  expect_refused(tn, with({"--seed", "7"}), {"rank 1 differs from rank 0 in --seed", "(not given)"});
  expect_refused(tn, {"tune", "missing.json", "--out", out()}, {"rank 1 could not start (exit 2)", "missing.json"});
  // --stop-after on every rank: exit 4 once rank 0 wrote everything (a worker's early 4 no longer aborts it).
  EXPECT_EQ(mpmd(with({"--stop-after", "3"}), with({"--stop-after", "3"})), 4) << err_;
  for (const char* f : {"summary.json", "report.md", "best.json", "history.csv"})
    EXPECT_TRUE(fs::exists(root_ / "out" / f)) << f << "\n" << err_;
  EXPECT_EQ(err_.find("MPI_ABORT"), std::string::npos) << err_;
}

}  // namespace
}  // namespace usv

#endif  // USVBENCH_HAVE_MPI
