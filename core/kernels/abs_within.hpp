// Whether every |p[i]| <= lim, two SSE2 lanes at a time: the run loop checks
// the whole closed-loop state (divergence) and the node derivative
// (finiteness) once per step, and GCC does not vectorise the scalar form of
// this reduction (a double compare or-ed into a flag). Any length: packets,
// then a scalar entry for an odd tail.
#pragma once

#include <cmath>

#include <emmintrin.h>

namespace usv {

// p: n doubles from a 16-byte aligned address (a StateVec's data()). False
// for NaN (cmpnle: not (|x| <= lim), true for unordered operands).
inline bool all_abs_within(const double* p, int n, double lim) {
  const __m128d abs_mask = _mm_castsi128_pd(_mm_set1_epi64x(0x7fffffffffffffffLL));
  const __m128d l = _mm_set1_pd(lim);
  __m128d bad = _mm_setzero_pd();
  const int pairs = n / 2;
#pragma GCC unroll 4
  for (int k = 0; k < pairs; ++k)
    bad = _mm_or_pd(bad, _mm_cmpnle_pd(_mm_and_pd(_mm_load_pd(p + 2 * k), abs_mask), l));
  bool ok = _mm_movemask_pd(bad) == 0;
  if (n % 2 != 0) ok &= std::fabs(p[n - 1]) <= lim;
  return ok;
}

}  // namespace usv
