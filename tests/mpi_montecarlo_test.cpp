// usvbench-mpi montecarlo under mpirun: the same bytes as one usvbench process
// at 1, 2 and 3 ranks; a rank killed mid-sweep ends the job with a message, and
// --resume (with 2 ranks, or with plain usvbench) completes it to the same bytes.
// usvbench-mpi benchmark: the same bytes as one process at 2 ranks.
#include "test_paths.hpp"
#include <gtest/gtest.h>

#ifdef USVBENCH_HAVE_MPI

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "experiments/sim/scenario.hpp"
#include "spawn_logged.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

namespace fs = std::filesystem;
using test::slurp;

int wait_for(pid_t pid) {
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

int run(const std::vector<std::string>& argv, const std::string& log) { return wait_for(test::spawn_logged(argv, log)); }

std::vector<std::string> mpirun(int n) {
  return {USVBENCH_MPIRUN, "--allow-run-as-root", "--oversubscribe", "-n", std::to_string(n), USVBENCH_MPI_BINARY};
}

std::string root_dir() {
  static const std::string d = [] {
    const std::string r = (fs::temp_directory_path() / ("usvbench_mpi_" + std::to_string(::getpid()))).string();
    fs::remove_all(r);
    fs::create_directories(r);
    return r;
  }();
  return d;
}

std::string sweep_file(long runs, double t_final) {
  json s = load_json_file(test::source_path("sweeps/paper_straight_mc.json"));
  s["runs"] = runs;
  s["configurations"] = json::array({s["configurations"][0], s["configurations"][1]});
  json base = load_json_file(test::source_path("scenarios/paper_straight.json"));
  base["simulation"]["t_final"] = t_final;
  s["base"] = base;
  const std::string p = root_dir() + "/sweep_" + std::to_string(runs) + ".json";
  std::ofstream(p) << s.dump(2);
  return p;
}

const char* kFiles[] = {"runs.csv", "summary.json", "summary.csv", "paired.json", "paired.csv", "report.md"};

TEST(MpiMonteCarlo, OneTwoAndThreeRanksGiveTheBytesOfOneProcess) {
  const std::string sweep = sweep_file(7, 3), single = root_dir() + "/single";
  ASSERT_EQ(run({USVBENCH_BINARY, "montecarlo", sweep, "--out", single, "--no-figures"}, root_dir() + "/single.log"), 0);
  for (int n : {1, 2, 3}) {
    const std::string out = root_dir() + "/ranks" + std::to_string(n);
    auto argv = mpirun(n);
    for (const char* a : {"montecarlo", sweep.c_str(), "--out", out.c_str(), "--no-figures", "--threads", "1"})
      argv.push_back(a);
    ASSERT_EQ(run(argv, out + ".log"), 0) << slurp(out + ".log");
    for (const char* f : kFiles) EXPECT_EQ(slurp(single + "/" + f), slurp(out + "/" + f)) << n << " ranks: " << f;
    if (n == 1) continue;
    // The exit line gives one waiting fraction in [0, 1] per worker rank (rank 0 never waits).
    const std::string log = slurp(out + ".log"), key = "worker ranks 1.." + std::to_string(n - 1) + " waited for work:";
    const std::size_t at = log.find(key);
    ASSERT_NE(at, std::string::npos) << log;
    std::istringstream fractions(log.substr(at + key.size(), log.find('\n', at) - at - key.size()));
    int count = 0;
    for (double x = 0; fractions >> x; ++count) EXPECT_TRUE(x >= 0 && x <= 1) << x;
    EXPECT_EQ(count, n - 1) << log;
  }
}

// The PID of the rank-`rank` process of the job writing to `out` (from /proc).
pid_t find_rank(const std::string& out, int rank) {
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmd = slurp(e.path().string() + "/cmdline"), env = slurp(e.path().string() + "/environ");
    for (auto& c : cmd) c = c == '\0' ? ' ' : c;
    if (cmd.find(USVBENCH_MPI_BINARY) != 0 || cmd.find(out) == std::string::npos) continue;
    if (env.find(std::string("OMPI_COMM_WORLD_RANK=") + std::to_string(rank) + '\0') != std::string::npos)
      return static_cast<pid_t>(std::stol(name));
  }
  return -1;
}

TEST(MpiMonteCarlo, AKilledRankEndsTheJobAndResumeCompletesItToTheSameBytes) {
  const std::string sweep = sweep_file(40, 20), single = root_dir() + "/single40";
  ASSERT_EQ(run({USVBENCH_BINARY, "montecarlo", sweep, "--out", single, "--no-figures"}, single + ".log"), 0);
  const std::string out = root_dir() + "/killed";
  auto argv = mpirun(3);
  for (const char* a : {"montecarlo", sweep.c_str(), "--out", out.c_str(), "--no-figures", "--threads", "1"})
    argv.push_back(a);
  const pid_t job = test::spawn_logged(argv, out + ".log");
  ASSERT_GT(job, 0);
  // Wait until the journal holds a few rows, then kill rank 1.
  pid_t victim = -1;
  for (int i = 0; i < 600 && victim < 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const std::string j = slurp(out + "/runs.journal.csv");
    if (std::count(j.begin(), j.end(), '\n') > 6) victim = find_rank(out, 1);
  }
  ASSERT_GT(victim, 0) << "rank 1 not found";
  ::kill(victim, SIGKILL);
  const int rc = wait_for(job);
  EXPECT_NE(rc, 0);
  const std::string log = slurp(out + ".log");
  EXPECT_NE(log.find("signal 9"), std::string::npos) << log;
  const std::string partial = slurp(out + "/runs.journal.csv");
  const auto rows = std::count(partial.begin(), partial.end(), '\n') - 1;
  EXPECT_GT(rows, 0);
  EXPECT_LT(rows, 80) << "the job finished before the kill took effect";
  ASSERT_FALSE(fs::exists(out + "/runs.csv"));
  // Resume the same partial folder twice: with 2 ranks and with plain usvbench.
  const std::string a = root_dir() + "/resumed_mpi", b = root_dir() + "/resumed_plain";
  fs::copy(out, a, fs::copy_options::recursive);
  fs::copy(out, b, fs::copy_options::recursive);
  auto ra = mpirun(2);
  for (const char* x : {"montecarlo", sweep.c_str(), "--out", a.c_str(), "--no-figures", "--resume", "--threads", "1"})
    ra.push_back(x);
  ASSERT_EQ(run(ra, a + ".log"), 0) << slurp(a + ".log");
  ASSERT_EQ(run({USVBENCH_BINARY, "montecarlo", sweep, "--out", b, "--no-figures", "--resume"}, b + ".log"), 0)
      << slurp(b + ".log");
  for (const char* f : kFiles) {
    EXPECT_EQ(slurp(single + "/" + f), slurp(a + "/" + f)) << "mpi resume: " << f;
    EXPECT_EQ(slurp(single + "/" + f), slurp(b + "/" + f)) << "plain resume: " << f;
  }
}

TEST(MpiBenchmark, TwoRanksGiveTheBytesOfOneProcess) {
  // The smallest run of suites/paper.json: every stage (normalisers, tuning, held-out draws,
  // statistics) with a design that cannot conclude (--force).
  const std::vector<std::string> args = {"benchmark", test::source_path("suites/paper.json"), "--profile", "quick",
                                         "--budget", "2", "--tuning-seeds", "1", "--heldout", "6", "--force",
                                         "--no-figures", "--threads", "1", "--progress", "never", "--out"};
  const std::string single = root_dir() + "/bench_single", ranks = root_dir() + "/bench_ranks2";
  std::vector<std::string> a = {USVBENCH_BINARY};
  a.insert(a.end(), args.begin(), args.end());
  a.push_back(single);
  ASSERT_EQ(run(a, single + ".log"), 0) << slurp(single + ".log");
  std::vector<std::string> b = mpirun(2);
  b.insert(b.end(), args.begin(), args.end());
  b.push_back(ranks);
  ASSERT_EQ(run(b, ranks + ".log"), 0) << slurp(ranks + ".log");
  for (const char* f : {"design.json", "tuning.json", "per_draw.csv", "leaderboard.csv", "leaderboard.json",
                        "verdicts.json"})  // report.md names its own folder
    EXPECT_EQ(slurp(single + "/" + f), slurp(ranks + "/" + f)) << f;
}

}  // namespace
}  // namespace usv

#endif  // USVBENCH_HAVE_MPI
