#include "analysis/benchmark_design.hpp"

#include <algorithm>
#include <vector>

#include "analysis/statistics.hpp"

namespace usv::stats {

double wilcoxon_smallest_p(int n, int exact_max_n) {
  if (n <= 0) return 1.0;
  // n distinct positive differences: W+ = n(n+1)/2, W- = 0, the extreme of the null distribution.
  std::vector<double> d(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) d[static_cast<std::size_t>(i)] = i + 1.0;
  return wilcoxon_signed_rank(d, exact_max_n).p_value;
}

double smallest_attainable_holm_p(int n, int family_size, int exact_max_n) {
  if (family_size <= 0) return 1.0;
  return std::min(1.0, family_size * wilcoxon_smallest_p(n, exact_max_n));
}

}  // namespace usv::stats
