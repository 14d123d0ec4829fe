#include "experiments/task_distributor.hpp"

#include <exception>
#include <mutex>

#include <omp.h>

namespace usv {

void LocalDistributor::run(long n, const Compute& compute, const Consume& consume) {
  std::mutex lock;
  std::exception_ptr error;
  const int nt = threads_ > 0 ? threads_ : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt)
  for (long i = 0; i < n; ++i) {
    std::string payload;
    try {
      payload = compute(i);
    } catch (...) {
      std::lock_guard<std::mutex> g(lock);
      if (!error) error = std::current_exception();
      continue;
    }
    std::lock_guard<std::mutex> g(lock);
    if (!error) {
      try {
        consume(i, std::move(payload));
      } catch (...) {
        error = std::current_exception();
      }
    }
  }
  if (error) std::rethrow_exception(error);
}

std::vector<std::string> LocalDistributor::map_all(long n, const Compute& compute) {
  std::vector<std::string> out(static_cast<std::size_t>(n));
  run(n, compute, [&out](long i, std::string&& p) { out[static_cast<std::size_t>(i)] = std::move(p); });
  return out;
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
