// Cube roots for the hot path: cbrt_positive (one number) and
// cbrt_positive_packed (two, in the lanes of one SSE2 register, bit for bit the
// scalar form). The sliding surfaces' powers |x|^(5/3), |x|^(1/3) are built on
// them (core/kernels/power.hpp). x86-64 always has SSE2.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

#include <emmintrin.h>

namespace usv {

// cbrt(x) for finite x > 0 of normal magnitude, std::cbrt otherwise (0,
// subnormals, inf, NaN: not on the hot path). glibc's cbrt costs ~130
// instructions with its frexp/ldexp calls; this is the classic fdlibm/FreeBSD
// scheme (~40, no calls): a 5-bit guess from the exponent bits, a polynomial
// to 23 bits, a rounding to 23 bits, and one Halley step to 53 bits
// (tests/kernels_test.cpp checks it against long double cbrtl and std::cbrt).
inline double cbrt_positive(double x) {
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  const std::uint32_t hx = static_cast<std::uint32_t>(bits >> 32);
  if (hx < 0x00100000u || hx >= 0x7ff00000u) return std::cbrt(x);  // 0, subnormal, inf, NaN or negative
  constexpr std::uint32_t B1 = 715094163;  // (1023 - 1023/3 - 0.03306235651) 2^20
  std::uint64_t tb = static_cast<std::uint64_t>(hx / 3 + B1) << 32;
  double t;
  std::memcpy(&t, &tb, sizeof t);
  // |1/cbrt(x) - p(x)| < 2^-23.5
  constexpr double P0 = 1.87595182427177009643, P1 = -1.88497979543377169875, P2 = 1.621429720105354466140,
                   P3 = -0.758397934778766047437, P4 = 0.145996192886612446982;
  double r = (t * t) * (t / x);
  t = t * ((P0 + r * (P1 + r * P2)) + ((r * r) * r) * (P3 + r * P4));
  // Round t away from zero to 23 bits: t*t is then exact.
  std::memcpy(&tb, &t, sizeof tb);
  tb = (tb + 0x80000000u) & 0xffffffffc0000000ull;
  std::memcpy(&t, &tb, sizeof t);
  // One Halley step, t + t (x - t^3) / (2 t^3 + x), fdlibm's step written
  // with one division instead of two (the cube root sits on the critical path
  // of every closed-loop stage). t^3 = a + b exactly: s = t^2
  // is exact (<= 46 bits), its top 24 bits s_hi and the rest s_lo (<= 22 bits)
  // times t (23 bits) are exact products, and x - a is exact (Sterbenz: a is
  // within 2^-21 of x), so the numerator is rounded once. Error below 0.51
  // ulp (the final addition), against fdlibm's 0.667 (tests/kernels_test.cpp),
  // for x in [2^-1000, 2^1020), where every product is exact and 2 t^3 + x is
  // finite; beyond, fdlibm's two-division step.
  const double s = t * t;
  if (hx < 0x01700000u || hx >= 0x7fb00000u) {  // x < 2^-1000 or x >= 2^1020: fdlibm's own step
    // (below, b = s_lo t could lose bits to underflow and 2 t^3 + x overflow)
    r = x / s;
    const double w = t + t;
    r = (r - t) / (w + r);
    return t + t * r;
  }
  double s_hi;
  std::uint64_t sb;
  std::memcpy(&sb, &s, sizeof sb);
  sb &= 0xffffffffe0000000ull;
  std::memcpy(&s_hi, &sb, sizeof s_hi);
  const double a = s_hi * t, b = (s - s_hi) * t;
  const double num = (x - a) - b;
  const double den = (a + a + x) + (b + b);
  return t + t * (num / den);
}

namespace detail {
// Both lanes of a packed constant, 16-byte aligned: one load (or a memory
// operand) instead of the scalar load and unpack that _mm_set1_pd compiles to.
struct alignas(16) Packed2 {
  double v[2];
  __m128d get() const { return _mm_load_pd(v); }
};
inline constexpr Packed2 kCbrtP0{{1.87595182427177009643, 1.87595182427177009643}},
    kCbrtP1{{-1.88497979543377169875, -1.88497979543377169875}},
    kCbrtP2{{1.621429720105354466140, 1.621429720105354466140}},
    kCbrtP3{{-0.758397934778766047437, -0.758397934778766047437}},
    kCbrtP4{{0.145996192886612446982, 0.145996192886612446982}};

// cbrt_positive of both lanes of x, each finite, positive and normal: the
// same operations as cbrt_positive lane by lane, the guess from the exponent
// bits included (hx / 3 as (hx 0xaaaaaaab) >> 33 by pmuludq, which is what the
// compiler makes of the scalar division; hx / 3 + B1 < 2^32, so the 64-bit
// add equals the 32-bit one). Bit for bit cbrt_positive (tests/kernels_test.cpp).
inline __m128d cbrt_positive_packed(__m128d x) {
  constexpr long long B1 = 715094163;  // (1023 - 1023/3 - 0.03306235651) 2^20
  const __m128i hx = _mm_srli_epi64(_mm_castpd_si128(x), 32);
  const __m128i q = _mm_srli_epi64(_mm_mul_epu32(hx, _mm_set1_epi64x(0xaaaaaaabll)), 33);
  __m128d t = _mm_castsi128_pd(_mm_slli_epi64(_mm_add_epi64(q, _mm_set1_epi64x(B1)), 32));
  __m128d r = _mm_mul_pd(_mm_mul_pd(t, t), _mm_div_pd(t, x));
  const __m128d lo = _mm_add_pd(kCbrtP0.get(), _mm_mul_pd(r, _mm_add_pd(kCbrtP1.get(), _mm_mul_pd(r, kCbrtP2.get()))));
  const __m128d hi =
      _mm_mul_pd(_mm_mul_pd(_mm_mul_pd(r, r), r), _mm_add_pd(kCbrtP3.get(), _mm_mul_pd(r, kCbrtP4.get())));
  t = _mm_mul_pd(t, _mm_add_pd(lo, hi));
  __m128i tb = _mm_castpd_si128(t);
  tb = _mm_and_si128(_mm_add_epi64(tb, _mm_set1_epi64x(0x80000000ll)),
                     _mm_set1_epi64x(static_cast<long long>(0xffffffffc0000000ull)));
  t = _mm_castsi128_pd(tb);
  const __m128d s = _mm_mul_pd(t, t);
  const __m128d s_hi = _mm_castsi128_pd(
      _mm_and_si128(_mm_castpd_si128(s), _mm_set1_epi64x(static_cast<long long>(0xffffffffe0000000ull))));
  const __m128d a = _mm_mul_pd(s_hi, t), b = _mm_mul_pd(_mm_sub_pd(s, s_hi), t);
  const __m128d num = _mm_sub_pd(_mm_sub_pd(x, a), b);
  const __m128d den = _mm_add_pd(_mm_add_pd(_mm_add_pd(a, a), x), _mm_add_pd(b, b));
  return _mm_add_pd(t, _mm_mul_pd(t, _mm_div_pd(num, den)));
}

// Both lanes of x in [2^-1000, 2^1020), where cbrt_positive takes its
// one-division step (false for NaN); other lanes go through the scalar form.
inline bool cbrt_fast_range(__m128d x) {
  const __m128d ok = _mm_and_pd(_mm_cmpge_pd(x, _mm_set1_pd(0x1p-1000)), _mm_cmplt_pd(x, _mm_set1_pd(0x1p1020)));
  return _mm_movemask_pd(ok) == 3;
}
}  // namespace detail

}  // namespace usv
