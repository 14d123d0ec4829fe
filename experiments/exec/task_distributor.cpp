#include "experiments/exec/task_distributor.hpp"

#include "experiments/exec/task_pool.hpp"

namespace usv {

void LocalDistributor::run(long n, const Compute& compute, const Consume& consume) {
  // The run engine's scheduling and error rules (lowest failing index rethrown); no payload is kept.
  for_each_task<std::string>(n, threads_, compute, [&consume](long i, std::string&& p) { consume(i, std::move(p)); });
}

std::vector<std::string> LocalDistributor::map_all(long n, const Compute& compute) {
  return run_tasks<std::string>(n, threads_, compute);
}

namespace {
TaskDistributor* g_installed = nullptr;
}

TaskDistributor& task_distributor(int threads) {
  static LocalDistributor local;
  TaskDistributor& d = g_installed ? *g_installed : local;
  d.set_threads(threads);
  return d;
}

void install_task_distributor(TaskDistributor* d) { g_installed = d; }

}  // namespace usv
