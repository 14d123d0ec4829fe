#include "experiments/exec/task_pool.hpp"

#include <string>

#include <omp.h>

#include "core/params.hpp"

namespace usv {

int resolve_threads(int requested) {
  if (requested == 0) return omp_get_max_threads();
  if (requested < 1 || requested > kMaxThreads)
    throw InputError("--threads: must be 0 (all cores) or between 1 and " + std::to_string(kMaxThreads) + " (got " +
                     std::to_string(requested) + ")");
  return requested;
}

void parallel_for_dynamic(long n, int threads, const std::function<void(long)>& body) {
  const int t = resolve_threads(threads);
#pragma omp parallel for schedule(dynamic, 1) num_threads(t)
  for (long i = 0; i < n; ++i) body(i);
}

}  // namespace usv
