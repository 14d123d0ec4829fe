// Where the independent tasks of a sweep or of one tuning evaluation run: the
// threads of this process (OpenMP), or the ranks of an MPI job (usvbench-mpi,
// experiments/exec/mpi/). The callers (Monte Carlo, tuning) see one interface and
// produce the same bytes whichever distributor runs them.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace usv {

class TaskDistributor {
 public:
  using Compute = std::function<std::string(long index)>;               // thread-safe, any process
  using Consume = std::function<void(long index, std::string&& payload)>;  // writer process, one thread
  virtual ~TaskDistributor() = default;

  // Runs compute(i) once for every i in [0, n), somewhere; on the writer process
  // consume(i, payload) is called once per i from a single thread, in completion
  // order (callers that need an order sort by index). Exceptions from compute end
  // the call (locally: rethrown; MPI: the job is ended with the message).
  virtual void run(long n, const Compute& compute, const Consume& consume) = 0;

  // Every process receives every payload, ordered by index: all ranks of an MPI
  // job then take the same decisions (a tuner's next candidate) from the same data.
  virtual std::vector<std::string> map_all(long n, const Compute& compute) = 0;

  // The one process that writes files and prints results.
  virtual bool is_writer() const = 0;
  virtual int processes() const = 0;
  // OpenMP threads per process (0: the OpenMP default).
  virtual void set_threads(int threads) = 0;
  // Waits until every process arrived here (the writer prepared the folder).
  virtual void barrier() {}

  // A process's resolved set-up as (item, value) pairs in a fixed order: the
  // command, the digests of its inputs, its options, the version. Called by
  // every process once its inputs are loaded and checked, before anything is
  // written. One process: nothing to compare. MPI: every rank's items reach
  // every rank, and a rank whose items differ from rank 0's, or that could not
  // start, is an InputError on every rank naming that rank and the first
  // differing item, so that every rank leaves the same way and none waits.
  using SetupItems = std::vector<std::pair<std::string, std::string>>;
  virtual void check_same_setup(const SetupItems& items) { (void)items; }
};

// OpenMP threads of this process (threads = 0: the OpenMP default).
class LocalDistributor final : public TaskDistributor {
 public:
  explicit LocalDistributor(int threads = 0) : threads_(threads) {}
  void run(long n, const Compute& compute, const Consume& consume) override;
  std::vector<std::string> map_all(long n, const Compute& compute) override;
  bool is_writer() const override { return true; }
  int processes() const override { return 1; }
  void set_threads(int threads) override { threads_ = threads; }
  int threads() const { return threads_; }

 private:
  int threads_;
};

// The distributor the commands use, set to `threads` per process;
// LocalDistributor unless a front end (the MPI executable) installed another.
TaskDistributor& task_distributor(int threads);
void install_task_distributor(TaskDistributor* d);  // nullptr restores the local one

}  // namespace usv
