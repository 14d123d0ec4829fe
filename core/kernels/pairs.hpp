// The vessel's part of a closed-loop state, x[0..5], split into eta = x[0..2]
// and nu = x[3..5] by three 16-byte reads [0,1] [2,3] [4,5]: the packets in
// which RK4's vector updates (integrators/rk4.hpp) have just stored the stage
// state, so each read is forwarded from one store. The compiler's own copy of
// two 3-vectors reads [0,1] [2] [3,4] [5], and [3,4] spans two stores still in
// flight, so that read waits for both to retire (a store-forwarding stall) in
// every stage. The values are moved bit for bit.
#pragma once

#include <emmintrin.h>

namespace usv {

// p: six doubles; eta, nu: three each.
inline void split_vessel_pairs(const double* p, double* eta, double* nu) {
  const __m128d a = _mm_loadu_pd(p), b = _mm_loadu_pd(p + 2), c = _mm_loadu_pd(p + 4);
  _mm_storeu_pd(eta, a);
  _mm_store_sd(eta + 2, b);
  _mm_storeh_pd(nu, b);
  _mm_storeu_pd(nu + 1, c);
}

}  // namespace usv
