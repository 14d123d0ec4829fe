// main() of usvbench-mpi: the usvbench command line (cli/*.cpp, cli/main.cpp compiled
// with its entry point renamed run_cli) inside an MPI job.
//  * montecarlo and tune spread their tasks over the ranks (MpiDistributor);
//    rank 0 alone writes files and prints; the other ranks' stdout and stderr
//    are discarded (their errors reach rank 0, which ends the job with them).
//  * every other subcommand (simulate, reproduce, merge, replay, ...) runs on
//    rank 0 only.
//  * a rank whose command fails ends the whole job with its exit code
//    (MPI_Abort), so no rank waits forever for one that has stopped.
#include <mpi.h>

#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <string>

#include "experiments/exec/mpi/mpi_distributor.hpp"

int run_cli(int argc, char** argv);

namespace {
bool distributed_command(int argc, char** argv) {
  if (argc < 2) return false;
  const std::string cmd = argv[1];
  if (cmd != "montecarlo" && cmd != "tune" && cmd != "compare") return false;
  for (int i = 2; i < argc; ++i)
    if (std::strcmp(argv[i], "--replay") == 0 || std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0)
      return false;
  return true;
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
  int rc = 0;
  if (rank != 0) {
    usv::set_mpi_diagnostic_fd(::dup(2));
    if (!std::freopen("/dev/null", "w", stdout) || !std::freopen("/dev/null", "w", stderr)) rc = 1;
  }
  if (distributed || rank == 0) {
    usv::MpiDistributor d;
    usv::install_task_distributor(&d);
    rc = run_cli(argc, argv);
    usv::install_task_distributor(nullptr);
    if (rank == 0 && distributed && d.processes() > 1 && !d.idle_fractions().empty()) {
      // Rank 0 serves and computes, it never waits for work: only the workers' shares are listed.
      std::string f;
      const auto& idle = d.idle_fractions();
      for (std::size_t r = 1; r < idle.size(); ++r) f += " " + std::to_string(idle[r]).substr(0, 5);
      std::fprintf(stderr, "usvbench-mpi: %d ranks; fraction of the wall time worker ranks 1..%d waited for work:%s\n",
                   d.processes(), d.processes() - 1, f.c_str());
    }
  }
  if (rc != 0) {
    std::fflush(nullptr);
    MPI_Abort(MPI_COMM_WORLD, rc);
  }
  MPI_Finalize();
  return 0;
}
