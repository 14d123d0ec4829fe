// SIGINT or SIGTERM to mpirun in the middle of `usvbench-mpi montecarlo`
// (Open MPI forwards it to every rank as SIGTERM): the job ends within seconds
// through MPI_Abort with 143, the output folder keeps no lock file (rank 0 removes
// it before MPI_Abort ends the job), and --resume on the folder finishes the
// sweep. A lock file whose holder died without removing it (SIGKILL) refuses
// nothing: the lock is flock(2), released by the kernel with its holder.
#include "test_paths.hpp"
#include <gtest/gtest.h>

#ifdef USVBENCH_HAVE_MPI

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "core/json_file.hpp"
#include "experiments/io/output_lock.hpp"
#include "temp_dir_test.hpp"
#include "spawn_logged.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

namespace fs = std::filesystem;
using test::slurp;

// The exit code of `pid` within `seconds` (128 + signal when killed), or -1 after killing it.
int wait_bounded(pid_t pid, double seconds) {
  const auto t0 = std::chrono::steady_clock::now();
  for (;;) {
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > seconds) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

class MpiInterruptTest : public test::TempDirTest {
 protected:
  std::string sweep(long runs, double t_final) {
    json s = load_json_file(test::source_path("sweeps/paper_straight_mc.json"));
    json base = load_json_file(test::source_path("scenarios/paper_straight.json"));
    base["simulation"]["t_final"] = t_final;
    s["base"] = base;
    s["runs"] = runs;
    s["configurations"] = json::array({s["configurations"][1]});
    const fs::path p = root_ / "sweep.json";
    std::ofstream(p) << s.dump(2);
    return p.string();
  }
};

TEST_F(MpiInterruptTest, SignalToMpirunEndsTheJobWithoutALockAndResumeFinishesTheSweep) {
  const std::string sw = sweep(200, 20);
  for (const int sig : {SIGINT, SIGTERM}) {
    SCOPED_TRACE(sig);
    const std::string out = (root_ / ("out" + std::to_string(sig))).string();
    const pid_t job = test::spawn_logged({USVBENCH_MPIRUN, "--allow-run-as-root", "--oversubscribe", "-n", "2", USVBENCH_MPI_BINARY,
                             "montecarlo", sw, "--out", out, "--no-figures", "--threads", "1"},
                            out + ".log");
    ASSERT_GT(job, 0);
    bool started = false;  // a few rows in the journal: the ranks are computing
    for (int i = 0; i < 1200 && !started; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      const std::string j = slurp(out + "/runs.journal.csv");
      started = std::count(j.begin(), j.end(), '\n') > 3;
    }
    ASSERT_TRUE(started) << slurp(out + ".log");
    ::kill(job, sig);
    const int rc = wait_bounded(job, 60);
    // mpirun forwards the signal as SIGTERM; the ranks end the job with 143 (mpirun, signalled itself, exits 1).
    const std::string log = slurp(out + ".log");
    EXPECT_GT(rc, 0) << log;
    EXPECT_NE(log.find("interrupted by SIGTERM; ending the job"), std::string::npos) << log;
    EXPECT_NE(log.find("with errorcode 143"), std::string::npos) << log;
    EXPECT_FALSE(fs::exists(out + "/" + kLockFileName)) << slurp(out + ".log");
    EXPECT_FALSE(fs::exists(out + "/runs.csv")) << "the job finished before the signal";
  }
  // --resume finishes an interrupted folder (one process).
  const std::string out = (root_ / ("out" + std::to_string(SIGINT))).string();
  const pid_t p = test::spawn_logged({USVBENCH_BINARY, "montecarlo", sw, "--out", out, "--no-figures", "--resume"}, out + ".resume");
  EXPECT_EQ(wait_bounded(p, 300), 0) << slurp(out + ".resume");
  EXPECT_TRUE(fs::exists(out + "/runs.csv"));
}

TEST_F(MpiInterruptTest, ALockFileLeftByAKilledHolderRefusesNothing) {
  const fs::path d = root_ / "stale";
  fs::create_directories(d);
  const pid_t dead = test::spawn_logged({"true"}, (root_ / "true.log").string());
  ASSERT_EQ(wait_bounded(dead, 30), 0);
  std::ofstream(d / kLockFileName) << dead << "\n";  // as a SIGKILLed holder leaves it
  {
    const OutputLock lock(d.string());
    EXPECT_EQ(std::stol(slurp((d / kLockFileName).string())), ::getpid());
  }
  EXPECT_FALSE(fs::exists(d / kLockFileName));
}

}  // namespace
}  // namespace usv

#endif  // USVBENCH_HAVE_MPI
