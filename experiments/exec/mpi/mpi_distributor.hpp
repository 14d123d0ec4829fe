// TaskDistributor over the ranks of an MPI job (Open MPI), for usvbench-mpi.
//
// run(): rank 0 is the coordinator and the only writer. It hands out blocks of
// task indices on request (MPI_ANY_SOURCE: a rank that finishes early, e.g.
// because its runs diverged, asks again at once), computes blocks itself on a
// second thread, and calls consume() for every result from its main thread.
// Only the main thread calls MPI (MPI_THREAD_FUNNELED). The coordinator polls
// with MPI_Iprobe and a short sleep instead of blocking, so that an
// oversubscribed rank 0 leaves its core to the workers.
//
// map_all(): rank r computes the indices i with i % size == r; MPI_Allgatherv
// gives every rank every payload in index order.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "experiments/exec/task_distributor.hpp"

namespace usv {

// Where this rank writes its fatal messages (a worker's stderr is discarded by
// mpi_main; it keeps a duplicate of the original descriptor for these).
void set_mpi_diagnostic_fd(int fd);

class MpiDistributor final : public TaskDistributor {
 public:
  MpiDistributor();  // after MPI_Init_thread
  void run(long n, const Compute& compute, const Consume& consume) override;
  std::vector<std::string> map_all(long n, const Compute& compute) override;
  bool is_writer() const override { return rank_ == 0; }
  int processes() const override { return size_; }
  void set_threads(int threads) override { local_.set_threads(threads); }
  void barrier() override;
  void check_same_setup(const SetupItems& items) override;
  // For a rank that left the command before check_same_setup (a bad option, an
  // unreadable file): takes part in the same collective with its exit code and
  // message, so that the other ranks refuse to start instead of waiting.
  void report_start_failure(int exit_code, const std::string& message);
  bool setup_checked() const { return setup_checked_; }
  // Called on this rank once the set-up check passed (mpi_main: a worker's stderr to /dev/null).
  void on_setup_checked(std::function<void()> f) { after_check_ = std::move(f); }
  int rank() const { return rank_; }

  // Per rank, from the last run() with more than one rank (on rank 0 only):
  // the fraction of the call's wall time spent waiting for work or results.
  const std::vector<double>& idle_fractions() const { return idle_fractions_; }

 private:
  void coordinate(long n, const Compute& compute, const Consume& consume);
  void work(const Compute& compute);
  int rank_ = 0, size_ = 1;
  LocalDistributor local_;
  double idle_seconds_ = 0;
  bool setup_checked_ = false;
  std::function<void()> after_check_;
  std::vector<double> idle_fractions_;
};

}  // namespace usv
