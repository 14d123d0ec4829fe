// The run loop's once-per-step state checks (experiments/sim/simulation.cpp):
//  all_within(x, lim): every |x_i| <= lim (false for NaN);
//  all_finite(x): x.allFinite() (no NaN, no inf).
// One form for every length, two lanes at a time (core/kernels/abs_within.hpp;
// tests/state_checks_test.cpp checks both against the definitions on NaN,
// inf, bounds, every length and every position of the offending entry).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/kernels/abs_within.hpp"
#include "core/types.hpp"

namespace usv {

// A StateVec's entries start at its own address, at Eigen's alignment.
static_assert(alignof(StateVec) >= 16, "StateVec storage is not 16-byte aligned");

inline bool all_within(const StateVec& x, double lim) {
  return all_abs_within(x.data(), static_cast<int>(x.size()), lim);
}

// Finite is |x| <= DBL_MAX (false for NaN and inf).
inline bool all_finite(const StateVec& x) { return all_within(x, std::numeric_limits<double>::max()); }

// The first entry of x that is NaN, inf or beyond the sane bound; -1 if none.
inline int first_divergent(const StateVec& x, double bound) {
  for (int i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i]) || std::fabs(x[i]) > bound) return i;
  return -1;
}

// NaN/Inf or a state beyond the sane bound: the offending index or -1. Once
// per step: |x_i| <= lim = min(bound, DBL_MAX) (formed once per run) is false
// exactly for NaN, inf and beyond-bound entries.
class DivergenceCheck {
 public:
  explicit DivergenceCheck(double bound)
      : bound_(bound), lim_(std::min(bound, std::numeric_limits<double>::max())) {}
  int index(const StateVec& x) const { return all_within(x, lim_) ? -1 : first_divergent(x, bound_); }

 private:
  double bound_, lim_;
};

}  // namespace usv
