// main() of usvbench-mpi: the usvbench command line (usv::cli::run, cli/entry.hpp)
// inside an MPI job.
//  * montecarlo, tune and benchmark spread their tasks over the ranks
//    (MpiDistributor); rank 0 alone writes files and prints. Before anything
//    is written every rank checks that every rank has the same set-up
//    (TaskDistributor::check_same_setup); a rank that left the command before
//    that check takes part in it here with its exit code and message, so the
//    others refuse too instead of waiting. Until the check a worker's stderr
//    goes to an anonymous file (that message); after it, stdout and stderr of
//    the workers are discarded (their errors reach rank 0 through MPI).
//  * every other subcommand (simulate, reproduce, merge, replay, ...) runs on
//    rank 0 only.
//  * first of all, the ranks exchange which of the two kinds they run: a rank
//    started with another kind (montecarlo on one rank, list or --help on
//    another) would never join the set-up check the others wait in, so every
//    rank ends with exit 2 and rank 0 names the ranks and their commands.
//  * at the end every rank meets the others (MPI_Ibarrier) and exits with its
//    own code. A worker that returned 4 (stopped by --stop-after) or 128 + a
//    signal, which rank 0 returns too once it has written its files, waits for
//    rank 0 up to kWorkerWait; with another non-zero code (its own failure,
//    while rank 0 may wait for it inside a collective) up to kFailWait. Rank 0
//    with a non-zero code has written what it writes and waits kFailWait.
//    Whoever is not met in time ends the job with MPI_Abort.
#include <mpi.h>

#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "experiments/exec/mpi/mpi_distributor.hpp"

namespace usv::cli {
int run(int argc, char** argv);  // cli/entry.hpp (cli/ is above this folder)
int preload_plugins(int argc, char** argv, std::string* message);
}

namespace {

constexpr double kWorkerWait = 3600;  // s a stopped worker waits for rank 0 to finish writing
constexpr double kFailWait = 10;      // s a failed rank waits for the others before ending the job
constexpr int kExitIncomplete = 4;    // cli/commands.hpp

// How long this rank waits for the others at the end (< 0: as long as it takes).
double final_wait(int rank, int rc) {
  if (rc == 0) return -1;
  if (rank != 0 && (rc == kExitIncomplete || rc >= 128)) return kWorkerWait;
  return kFailWait;
}

bool distributed_command(int argc, char** argv) {
  int first = 1;  // the subcommand, after the global options (--plugin PATH, --plugin=PATH)
  while (first < argc && std::strncmp(argv[first], "--plugin", 8) == 0)
    first += std::strcmp(argv[first], "--plugin") == 0 ? 2 : 1;
  if (first >= argc) return false;
  const std::string cmd = argv[first];
  if (cmd != "montecarlo" && cmd != "tune" && cmd != "benchmark") return false;
  for (int i = first + 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--replay") == 0 || std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0)
      return false;
  return true;
}

// Whether every rank runs a command of this rank's kind (distributed or rank 0
// only); a collective of every rank, before any other. On a mismatch rank 0
// prints which rank runs what.
bool same_kind_on_every_rank(int rank, bool distributed, int argc, char** argv) {
  constexpr int kLen = 64;
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  // The command, and the option that keeps it on rank 0 when there is one.
  std::string shown = argc >= 2 ? argv[1] : "(no command)";
  for (int i = 2; i < argc && !distributed; ++i)
    for (const char* o : {"--help", "-h", "--replay"})
      if (std::strcmp(argv[i], o) == 0) shown += std::string(" ") + o;
  char mine[kLen] = {};
  std::snprintf(mine, sizeof mine, "%c%s", distributed ? 'd' : 'l', shown.c_str());
  std::vector<char> all(static_cast<std::size_t>(kLen) * static_cast<std::size_t>(size));
  MPI_Allgather(mine, kLen, MPI_CHAR, all.data(), kLen, MPI_CHAR, MPI_COMM_WORLD);
  std::string differ;
  for (int r = 1; r < size; ++r) {
    const char* other = all.data() + static_cast<std::size_t>(r) * kLen;
    if (other[0] == all[0]) continue;
    if (differ.size() > 1000) {
      differ += ", ...";
      break;
    }
    differ += std::string(differ.empty() ? "" : ", ") + "rank " + std::to_string(r) + " `" + (other + 1) + "`" +
              (other[0] == 'd' ? " (spread over the ranks)" : " (rank 0 only)");
  }
  if (differ.empty()) return true;
  if (rank == 0)
    std::fprintf(stderr,
                 "usvbench-mpi: error: the ranks run different kinds of command: rank 0 `%s`%s, %s; montecarlo, "
                 "tune and benchmark run on every rank, other commands, --help and --replay on rank 0 only: start "
                 "every rank with the same command\n",
                 all.data() + 1, all[0] == 'd' ? " (spread over the ranks)" : " (rank 0 only)", differ.c_str());
  return false;
}

// Whether every rank loaded the plug-ins of the command line, before a command
// that runs on rank 0 only (the distributed ones load them inside the set-up
// check); a collective of every rank. Otherwise rank 0 prints the first
// refusing rank's message.
bool plugins_loaded_on_every_rank(int rank, int argc, char** argv) {
  constexpr int kLen = 1024;
  std::string message;
  const int rc = usv::cli::preload_plugins(argc, argv, &message);
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  char mine[kLen] = {};
  if (rc != 0) std::snprintf(mine, sizeof mine, "%s", message.empty() ? "a plug-in was refused" : message.c_str());
  std::vector<char> all(static_cast<std::size_t>(kLen) * static_cast<std::size_t>(size));
  MPI_Allgather(mine, kLen, MPI_CHAR, all.data(), kLen, MPI_CHAR, MPI_COMM_WORLD);
  for (int r = 0; r < size; ++r) {
    const char* m = all.data() + static_cast<std::size_t>(r) * kLen;
    if (m[0] == '\0') continue;
    if (rank == 0) std::fprintf(stderr, "usvbench-mpi: error: rank %d: %s\n", r, m);
    return false;
  }
  return true;
}

// The first line of `fd`'s file that starts with "usvbench" (the message of
// cli/main.cpp), without "usvbench: " or "usvbench: error: ", at most 1000 bytes.
std::string first_message(int fd) {
  std::string text, chunk(4096, '\0');
  if (::lseek(fd, 0, SEEK_SET) < 0) return "";
  for (ssize_t n; text.size() < (1u << 20) && (n = ::read(fd, chunk.data(), chunk.size())) > 0;)
    text.append(chunk.data(), static_cast<std::size_t>(n));
  for (std::size_t pos = 0; pos < text.size();) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    if (line.rfind("usvbench", 0) != 0) continue;
    for (const char* p : {"usvbench: error: ", "usvbench: "})
      if (line.rfind(p, 0) == 0) {
        line = line.substr(std::strlen(p));
        break;
      }
    return line.substr(0, 1000);
  }
  return "";
}

// Waits at most `seconds` (forever when < 0) for every rank at the final barrier.
bool meet(double seconds) {
  MPI_Request req;
  MPI_Ibarrier(MPI_COMM_WORLD, &req);
  const auto t0 = std::chrono::steady_clock::now();
  for (;;) {
    int done = 0;
    MPI_Test(&req, &done, MPI_STATUS_IGNORE);
    if (done) return true;
    if (seconds >= 0 && std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > seconds)
      return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

}  // namespace

int main(int argc, char** argv) {
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  if (provided < MPI_THREAD_FUNNELED) {
    std::fprintf(stderr, "usvbench-mpi: the MPI library does not provide MPI_THREAD_FUNNELED\n");
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  const bool distributed = distributed_command(argc, argv);
  if (!same_kind_on_every_rank(rank, distributed, argc, argv) ||
      (!distributed && !plugins_loaded_on_every_rank(rank, argc, argv))) {
    MPI_Finalize();
    return 2;
  }
  int rc = 0;
  int early_stderr = -1;  // a worker's stderr until the set-up check
  if (rank != 0) {
    usv::set_mpi_diagnostic_fd(::dup(2));
    FILE* capture = std::tmpfile();
    if (!std::freopen("/dev/null", "w", stdout) || !capture || ::dup2(::fileno(capture), 2) < 0) rc = 1;
    if (capture) early_stderr = ::fileno(capture);
    if (rc != 0) MPI_Abort(MPI_COMM_WORLD, rc);  // before any collective: nobody waits for this rank yet
  }
  if (distributed || rank == 0) {
    usv::MpiDistributor d;
    usv::install_task_distributor(&d);
    if (rank != 0)
      d.on_setup_checked([] {
        const int null = ::open("/dev/null", O_WRONLY);
        if (null >= 0 && null != 2) {
          ::dup2(null, 2);
          ::close(null);
        }
      });
    rc = usv::cli::run(argc, argv);
    usv::install_task_distributor(nullptr);
    if (distributed && !d.setup_checked()) {
      std::fflush(stderr);
      d.report_start_failure(rc, early_stderr >= 0 ? first_message(early_stderr) : "");
    }
    if (rank == 0 && distributed && d.processes() > 1 && !d.idle_fractions().empty()) {
      // Rank 0 serves and computes, it never waits for work: only the workers' shares are listed.
      std::string f;
      const auto& idle = d.idle_fractions();
      for (std::size_t r = 1; r < idle.size(); ++r) f += " " + std::to_string(idle[r]).substr(0, 5);
      std::fprintf(stderr, "usvbench-mpi: %d ranks; fraction of the wall time worker ranks 1..%d waited for work:%s\n",
                   d.processes(), d.processes() - 1, f.c_str());
    }
  }
  std::fflush(nullptr);
  if (!distributed) {  // the workers did nothing; rank 0's code is the job's
    if (rc != 0) MPI_Abort(MPI_COMM_WORLD, rc);
  } else if (!meet(final_wait(rank, rc))) {
    MPI_Abort(MPI_COMM_WORLD, rc);
  }
  MPI_Finalize();
  return rc;
}
