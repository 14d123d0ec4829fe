// cos and sin of one argument without a libm call, for the vessel's heading
// (VesselState::heading, core/types.hpp: once per closed-loop stage). The FreeBSD/fdlibm scheme: x reduced
// by n pi/2 (n = nearest integer of x 2/pi, pi/2 in a 33-bit head and a tail,
// Cody-Waite, with the rounding of the reduced argument carried as y), then the
// fdlibm minimax kernels __kernel_sin, __kernel_cos on [-pi/4, pi/4] (errors
// below 1 ulp there) and the quadrant n mod 4. For |x| <= kFastSinCosMax the
// head n pio2_1 is exact (n < 2^20, 33 + 20 bits) and the reduction error is
// below 2^-80 |n|, so the results are within ~1 ulp of the exact values
// (tests/kernels_test.cpp checks <= 2 ulp against sinl/cosl, plus
// 2^-60 absolute near the zeros); beyond, NaN and inf, std::cos/std::sin.
// ~50 instructions instead of glibc's ~90 for the pair; SSE2 only (the
// rounding to an integer by the 1.5 2^52 trick, no roundsd).
#pragma once

#include <cmath>

namespace usv {

constexpr double kFastSinCosMax = 1e5;  // |x| bound of the fast path (n <= 63663)

struct SinCos {
  double s = 0.0, c = 1.0;
};

namespace detail {
// fdlibm's __kernel_sin(y0, y1, iy) and __kernel_cos(y0, y1) (FreeBSD k_sin.c,
// k_cos.c) on [-pi/4, pi/4]; Tail = false: y1 = 0 (no reduction) and its terms dropped.
template <bool Tail>
inline SinCos kernel_sincos(double y0, double y1) {
  constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                   S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                   S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                   C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                   C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  const double z = y0 * y0;
  const double v = z * y0;
  const double rs = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
  const double w2 = z * z;
  const double rc = z * (C1 + z * (C2 + z * C3)) + w2 * w2 * (C4 + z * (C5 + z * C6));
  const double hz = 0.5 * z;
  const double wc = 1.0 - hz;
  if constexpr (Tail) {
    return {y0 - ((z * (0.5 * y1 - v * rs) - y1) - v * S1), wc + (((1.0 - wc) - hz) + (z * rc - y0 * y1))};
  } else {
    return {y0 + v * (S1 + z * rs), wc + (((1.0 - wc) - hz) + z * rc)};
  }
}
}  // namespace detail

inline SinCos fast_sincos(double x) {
  const double ax = std::fabs(x);
  if (ax < 0x1p-27) return {x, 1.0};  // sin x = x, cos x = 1 after rounding (and sin(-0) = -0)
  if (ax <= 0.7853981633974483) return detail::kernel_sincos<false>(x, 0.0);  // pi/4: x is its own reduction
  if (!(ax <= kFastSinCosMax)) return {std::sin(x), std::cos(x)};  // also NaN, inf
  constexpr double invpio2 = 6.36619772367581382433e-01;
  constexpr double pio2_1 = 1.57079632673412561417e+00;   // first 33 bits of pi/2
  constexpr double pio2_1t = 6.07710050650619224932e-11;  // pi/2 - pio2_1
  constexpr double toint = 6755399441055744.0;            // 1.5 2^52
  const double fn = (x * invpio2 + toint) - toint;  // nearest integer (round to even at ties)
  const int n = static_cast<int>(fn);
  const double r = x - fn * pio2_1;  // exact: fn pio2_1 has <= 53 bits
  const double w = fn * pio2_1t;
  const double y0 = r - w;
  const double y1 = (r - y0) - w;
  const SinCos k = detail::kernel_sincos<true>(y0, y1);
  switch (n & 3) {
    case 0: return k;
    case 1: return {k.c, -k.s};
    case 2: return {-k.s, -k.c};
    default: return {-k.c, k.s};
  }
}

}  // namespace usv
