// Loads of values an RK stage has just stored (fifth hot-path round).
//
// A load is forwarded from the store buffer only when one store in flight
// holds all of its bytes; a 16-byte load that spans two stores still in
// flight waits until both have committed to the cache. The closed-loop
// state of a stage is stored as 16-byte packets from its even indices
// (integrators/rk4.hpp) and its derivative entry by entry, so the compiler's
// habit of merging two neighbouring double loads into one 16-byte load puts
// such a wait on the critical path of every stage (the next stage's state is
// this one's output) whenever the pair straddles a packet boundary: the
// vessel's nu[0..1] (state entries 3, 4), the observer's z1^[0..1] and
// z3^[0..1] (entries 9, 10 and 15, 16), every pair of a derivative. These
// helpers keep the loads at the size of the stores.
#pragma once

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace usv {

// *p as an 8-byte load of its own: the empty asm makes the value opaque, so
// the compiler cannot merge the load with a neighbour's.
inline double fresh_load(const double* p) {
  double v = *p;
#if defined(__SSE2__)
  asm("" : "+x"(v));
#endif
  return v;
}

#if defined(__SSE2__)
// p[0], p[1] as one packet read in two 8-byte halves (movq + movhpd), for
// entries written one by one.
inline __m128d fresh_load_pair(const double* p) {
  __m128d lo = _mm_load_sd(p);
  asm("" : "+x"(lo));  // opaque: the compiler would otherwise merge the halves into one movupd
  return _mm_loadh_pd(lo, p + 1);
}
#endif

}  // namespace usv
