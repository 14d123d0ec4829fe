// The run loop's once-per-step state checks (experiments/sim/simulation.cpp),
// two SSE2 lanes at a time where available (x86-64 always has SSE2), scalar
// otherwise and for an odd tail.
#pragma once

#include <cmath>
#include <limits>

#include "core/types.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace usv {

#if defined(__SSE2__)
// The closed loop's lengths (16 and 18 entries, see integrators/rk4.hpp) take an
// unrolled form: a StateVec's entries start at its own address, which Eigen
// aligns to 16 bytes (its storage is a fixed-capacity array), so each packet is
// 3 instructions (and with the load folded in, compare, or) and no loop counter.
static_assert(alignof(StateVec) >= 16, "StateVec storage is not 16-byte aligned");
namespace detail {
template <int N>
inline bool all_within_fixed(const double* p, double lim) {
  static_assert(N % 2 == 0, "whole SSE2 packets only");
  const __m128d abs_mask = _mm_castsi128_pd(_mm_set1_epi64x(0x7fffffffffffffffLL));
  const __m128d l = _mm_set1_pd(lim);
  __m128d bad = _mm_setzero_pd();
  for (int i = 0; i < N; i += 2)  // cmpnle: not (|x| <= lim), true for NaN
    bad = _mm_or_pd(bad, _mm_cmpnle_pd(_mm_and_pd(_mm_load_pd(p + i), abs_mask), l));
  return _mm_movemask_pd(bad) == 0;
}
// 0 * x is +-0 for finite x and NaN for NaN and inf; or-ing the +-0s and NaNs
// of all entries gives a NaN (all-ones exponent, nonzero mantissa) exactly when
// one entry is not finite: 3 instructions per packet (zero, multiply by the
// entries read from memory, or).
template <int N>
inline bool all_finite_fixed(const double* p) {
  static_assert(N % 2 == 0, "whole SSE2 packets only");
  __m128d bad = _mm_setzero_pd();
  for (int i = 0; i < N; i += 2) bad = _mm_or_pd(bad, _mm_mul_pd(_mm_setzero_pd(), _mm_load_pd(p + i)));
  return _mm_movemask_pd(_mm_cmpunord_pd(bad, bad)) == 0;
}
}  // namespace detail
#endif

// Exactly the scalar predicates, lane by
// lane (tests/hot_path_test.cpp checks them against the scalar loops):
//  all_within(x, lim): every |x_i| <= lim (false for NaN);
//  all_finite(x): x.allFinite() (no NaN, no inf).
inline bool all_within(const StateVec& x, double lim) {
  const double* p = x.data();
  const int n = static_cast<int>(x.size());
  int i = 0;
#if defined(__SSE2__)
  if (n == 18) return detail::all_within_fixed<18>(p, lim);
  if (n == 16) return detail::all_within_fixed<16>(p, lim);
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

// Finite is |x| <= DBL_MAX (false for NaN and inf), the same check, except
// for the closed loop's lengths.
inline bool all_finite(const StateVec& x) {
#if defined(__SSE2__)
  if (x.size() == 18) return detail::all_finite_fixed<18>(x.data());
  if (x.size() == 16) return detail::all_finite_fixed<16>(x.data());
#endif
  return all_within(x, std::numeric_limits<double>::max());
}

}  // namespace usv
