// The design check of a paired comparison (docs/benchmark.md "Design check"):
// before any run, the smallest adjusted p the primary family can reach at the
// chosen number of held-out pairs. If it cannot fall below alpha, no outcome of
// the runs can make a comparison significant, and the benchmark refuses to run.
#pragma once

namespace usv::stats {

// Smallest two-sided p of wilcoxon_signed_rank (analysis/statistics.hpp) on n
// non-zero, untied paired differences: every difference of one sign. Exact for
// n <= exact_max_n: 2 / 2^n; beyond, the normal approximation with continuity
// correction of the same function. 1 for n = 0.
double wilcoxon_smallest_p(int n, int exact_max_n = 25);

// Smallest Holm-adjusted p of a family of `family_size` such tests, each on n
// pairs: Holm multiplies the smallest p by the family size, so
// min(1, family_size * wilcoxon_smallest_p(n)).
double smallest_attainable_holm_p(int n, int family_size, int exact_max_n = 25);

}  // namespace usv::stats
