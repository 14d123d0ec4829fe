// The run loop's once-per-step state checks (experiments/simulation.cpp),
// two SSE2 lanes at a time where available (x86-64 always has SSE2), scalar
// otherwise and for an odd tail.
#pragma once

#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "core/types.hpp"

namespace usv {

// Exactly the scalar predicates, lane by
// lane (tests/hot_path_test.cpp checks them against the scalar loops):
//  all_within(x, lim): every |x_i| <= lim (false for NaN);
//  all_finite(x): x.allFinite() (no NaN, no inf).
inline bool all_within(const StateVec& x, double lim) {
  const double* p = x.data();
  const int n = static_cast<int>(x.size());
  int i = 0;
#if defined(__SSE2__)
  const __m128d abs_mask = _mm_castsi128_pd(_mm_set1_epi64x(0x7fffffffffffffffLL));
  const __m128d l = _mm_set1_pd(lim);
  __m128d bad = _mm_setzero_pd();
  for (; i + 2 <= n; i += 2)  // cmpnle: not (|x| <= lim), true for NaN
    bad = _mm_or_pd(bad, _mm_cmpnle_pd(_mm_and_pd(_mm_loadu_pd(p + i), abs_mask), l));
  if (_mm_movemask_pd(bad) != 0) return false;
#endif
  bool ok = true;
  for (; i < n; ++i) ok &= std::fabs(p[i]) <= lim;
  return ok;
}

inline bool all_finite(const StateVec& x) {
  const double* p = x.data();
  const int n = static_cast<int>(x.size());
  int i = 0;
#if defined(__SSE2__)
  __m128d bad = _mm_setzero_pd();
  for (; i + 2 <= n; i += 2) {  // x - x is NaN exactly for NaN and inf
    const __m128d v = _mm_loadu_pd(p + i);
    const __m128d d = _mm_sub_pd(v, v);
    bad = _mm_or_pd(bad, _mm_cmpunord_pd(d, d));
  }
  if (_mm_movemask_pd(bad) != 0) return false;
#endif
  bool ok = true;
  for (; i < n; ++i) ok &= std::isfinite(p[i]);
  return ok;
}

}  // namespace usv
