// Run under mpirun -n 1|2|3: MpiDistributor::run hands every task to exactly one
// rank and delivers every result once to rank 0; map_all gives every rank every
// payload in index order. Exits non-zero (on any rank) when a property fails.
#include <mpi.h>

#include <cstdio>
#include <string>
#include <vector>

#include "experiments/exec/mpi/mpi_distributor.hpp"

int main(int argc, char** argv) {
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  int failures = 0;
  {
    usv::MpiDistributor d;
    d.set_threads(2);
    // Uneven task costs, like runs that diverge early.
    auto compute = [](long i) {
      volatile double x = 0;
      for (long k = 0; k < (i % 7) * 20000; ++k) x = x + 1e-9 * k;
      return "task" + std::to_string(i * i);
    };
    for (long n : {0L, 1L, 5L, 257L}) {
      std::vector<int> seen(static_cast<std::size_t>(n), 0);
      long calls = 0;
      d.run(n, compute, [&](long i, std::string&& s) {
        ++calls;
        if (i < 0 || i >= n || s != "task" + std::to_string(i * i)) ++failures;
        else ++seen[static_cast<std::size_t>(i)];
      });
      if (d.is_writer()) {
        if (calls != n) ++failures;
        for (int c : seen) failures += c != 1;
      } else if (calls != 0) {
        ++failures;  // only the writer consumes
      }
      const auto all = d.map_all(n, compute);
      if (static_cast<long>(all.size()) != n) ++failures;
      for (long i = 0; i < static_cast<long>(all.size()); ++i) failures += all[static_cast<std::size_t>(i)] != "task" + std::to_string(i * i);
    }
    int total = 0;
    MPI_Allreduce(&failures, &total, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
    if (d.is_writer()) std::printf("mpi_distributor_check: %d ranks, %d failures\n", d.processes(), total);
    failures = total;
  }
  MPI_Finalize();
  return failures == 0 ? 0 : 1;
}
