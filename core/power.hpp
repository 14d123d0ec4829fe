// |x|^a for x >= 0 with the way of evaluating it chosen once, at construction,
// from the exponent (the hot path calls the same few exponents millions of
// times: p/q = 5/3 and 2 - p/q = 1/3 of the sliding surfaces, 1/2 of fal).
// An exponent n/q with q in {1, 2, 3, 4} and 0 <= n <= 4q is a product of x and
// its root x^(1/q) (sqrt, sqrt of sqrt, cbrt): x^(n/q) = x^(n div q) (x^(1/q))^(n mod q),
// within a few ulp of the exact power (tests/power_test.cpp) and several times
// cheaper than std::pow (glibc: cbrt ~64 instructions, pow ~125). Any other
// exponent falls back to std::pow(x, a). Two powers of one denominator share
// the root: from_root(x, root(x)).
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace usv {

// cbrt(x) for finite x > 0 of normal magnitude, std::cbrt otherwise (0,
// subnormals, inf, NaN: not on the hot path). glibc's cbrt costs ~130
// instructions with its frexp/ldexp calls; this is the classic fdlibm/FreeBSD
// scheme (~40, no calls): a 5-bit guess from the exponent bits, a polynomial
// to 23 bits, a rounding to 23 bits, and one Halley step to 53 bits
// (tests/hot_path_test.cpp checks it against long double cbrtl and std::cbrt).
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
  // with one division instead of two (fourth hot-path round: the cube root
  // sits on the critical path of every stage). t^3 = a + b exactly: s = t^2
  // is exact (<= 46 bits), its top 24 bits s_hi and the rest s_lo (<= 22 bits)
  // times t (23 bits) are exact products, and x - a is exact (Sterbenz: a is
  // within 2^-21 of x), so the numerator is rounded once. Error below 0.51
  // ulp (the final addition), against fdlibm's 0.667 (tests/hot_path_test.cpp),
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

#if defined(__SSE2__)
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
// add equals the 32-bit one). Bit for bit cbrt_positive (tests/hot_path_test.cpp).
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
#endif

// cbrt_positive of two numbers at once: the same operations as cbrt_positive,
// lane by lane in SSE2 registers (detail::cbrt_positive_packed), so bit for
// bit cbrt_positive(a), cbrt_positive(b) (tests/hot_path_test.cpp) for about
// the instructions of one. Either input outside cbrt_positive's fast range:
// both through cbrt_positive.
inline void cbrt_positive_pair(double a, double b, double& ra, double& rb) {
#if defined(__SSE2__)
  const __m128d x = _mm_set_pd(b, a);
  if (detail::cbrt_fast_range(x)) {
    const __m128d out = detail::cbrt_positive_packed(x);
    ra = _mm_cvtsd_f64(out);
    rb = _mm_cvtsd_f64(_mm_unpackhi_pd(out, out));
    return;
  }
#endif
  ra = cbrt_positive(a);
  rb = cbrt_positive(b);
}

class Power {
 public:
  // The exponent a as a double: recognised when it equals n/q (rounded) for
  // one of the denominators above, std::pow otherwise.
  explicit Power(double a = 1.0) : a_(a) {
    for (int q = 1; q <= kMaxDen; ++q)
      for (int n = 0; n <= kMaxNum * q; ++n)
        if (static_cast<double>(n) / q == a) {
          set(n, q);
          return;
        }
  }
  // The exact rational exponent num/den (den > 0): 2 - 5/3 is 1/3 here, which
  // the double 2.0 - 5.0/3 is not.
  Power(int num, int den) : a_(static_cast<double>(num) / den) {
    if (den > 0 && num >= 0) {
      const int g = gcd(num, den);
      const int n = num / g, q = den / g;
      if (q <= kMaxDen && n <= kMaxNum * q) set(n, q);
    }
  }

  double exponent() const { return a_; }
  // The root the power is built from (0: none, std::pow).
  int denominator() const { return q_; }

  // x^(1/q) (x itself for the std::pow fallback, whose from_root ignores it).
  double root(double x) const {
    switch (q_) {
      case 2: return std::sqrt(x);
      case 3: return cbrt_positive(x);
      case 4: return std::sqrt(std::sqrt(x));
      default: return x;
    }
  }
  // x^a given r = root(x): one switch on the form chosen at construction.
  double from_root(double x, double r) const {
    switch (form_) {
      case 0: return 1.0;
      case 1: return r;
      case 2: return r * r;
      case 3: return r * r * r;
      case 4: return x;
      case 5: return x * r;
      case 6: return x * (r * r);
      case 7: return x * (r * r * r);
      case kPow: return std::pow(x, a_);
      default: {  // x^whole r^rem, whole >= 2
        double y = rem_ == 0 ? 1.0 : rem_ == 1 ? r : rem_ == 2 ? r * r : r * r * r;
        for (int i = 0; i < whole_; ++i) y *= x;
        return y;
      }
    }
  }
  double operator()(double x) const { return from_root(x, root(x)); }

 private:
  static constexpr int kMaxDen = 4, kMaxNum = 4;  // a <= 4
  static int gcd(int a, int b) { return b == 0 ? a : gcd(b, a % b); }
  static constexpr int kPow = 9, kGeneral = 8;
  void set(int n, int q) {
    q_ = q;
    whole_ = n / q;
    rem_ = n % q;
    form_ = whole_ <= 1 ? 4 * whole_ + rem_ : kGeneral;
  }
  double a_;
  int q_ = 0;      // 0: std::pow
  int whole_ = 0;  // n div q
  int rem_ = 0;    // n mod q
  int form_ = kPow;  // 4 whole + rem for whole <= 1 (1, r, r^2, r^3, x, x r, x r^2, x r^3), kGeneral, kPow
};

// sig^a(x) = sign(x)|x|^a with the power p (core/math.hpp's sig with p's exponent).
inline double sig(double x, const Power& p) {
  if (x == 0.0) return 0.0;
  const double m = p(std::fabs(x));
  return x > 0 ? m : -m;
}

// sig^a(x) and sig^b(x) of one x, sharing |x|'s root when a and b have the
// same denominator (binn_ntsm's p/q and 2 - p/q: one cbrt for both).
struct SigPair {
  double first = 0, second = 0;
};
inline SigPair sig_pair(double x, const Power& a, const Power& b) {
  if (x == 0.0) return {};
  const double ax = std::fabs(x);
  double ya, yb;
  if (a.denominator() == b.denominator()) {
    const double r = a.root(ax);
    ya = a.from_root(ax, r);
    yb = b.from_root(ax, r);
  } else {
    ya = a(ax);
    yb = b(ax);
  }
  return x > 0 ? SigPair{ya, yb} : SigPair{-ya, -yb};
}

// sig_pair(x, Power(5, 3), Power(1, 3)) without the dispatch on the forms: the
// paper's p/q = 5/3 and 2 - p/q = 1/3 (binn_ntsm, both surfaces). The same
// operations (r = cbrt_positive(|x|), |x| r^2 and r), bit for bit
// (tests/hot_path_test.cpp).
inline SigPair sig_pair_5_3(double x) {
  if (x == 0.0) return {};
  const double ax = std::fabs(x);
  const double r = cbrt_positive(ax);
  const double ya = ax * (r * r), yb = r;
  return x > 0 ? SigPair{ya, yb} : SigPair{-ya, -yb};
}

// sig_pair_5_3 of two numbers in one SSE2 pass: bit for bit sig_pair_5_3(x),
// sig_pair_5_3(y). When both |x|, |y| are in cbrt_positive's fast range (the
// hot path's case) everything stays packed: |x| and the sign bit by masks,
// r = cbrt_positive_packed(|x|), |x| r^2 and r, and the sign put back by OR
// (both are >= 0 or +0 after an underflow, so OR is the negation of the
// scalar form). Otherwise (a zero, subnormal, inf or NaN): sig_pair_5_3 each.
inline void sig_pair_5_3_two(double x, double y, SigPair& px, SigPair& py) {
#if defined(__SSE2__)
  const __m128d v = _mm_set_pd(y, x);
  const __m128d sign = _mm_set1_pd(-0.0);
  const __m128d a = _mm_andnot_pd(sign, v);
  if (detail::cbrt_fast_range(a)) {
    const __m128d r = detail::cbrt_positive_packed(a);
    const __m128d sg = _mm_and_pd(sign, v);
    const __m128d first = _mm_or_pd(_mm_mul_pd(a, _mm_mul_pd(r, r)), sg);
    const __m128d second = _mm_or_pd(r, sg);
    px = SigPair{_mm_cvtsd_f64(first), _mm_cvtsd_f64(second)};
    py = SigPair{_mm_cvtsd_f64(_mm_unpackhi_pd(first, first)), _mm_cvtsd_f64(_mm_unpackhi_pd(second, second))};
    return;
  }
#endif
  px = sig_pair_5_3(x);
  py = sig_pair_5_3(y);
}

}  // namespace usv
