// |x|^a for x >= 0 with the way of evaluating it chosen once, at construction,
// from the exponent (the hot path calls the same few exponents millions of
// times: p/q = 5/3 and 2 - p/q = 1/3 of the sliding surfaces, 1/2 of fal).
// An exponent n/q with q in {1, 2, 3, 4} and 0 <= n <= 4q is a product of x and
// its root x^(1/q) (sqrt, sqrt of sqrt, cbrt): x^(n/q) = x^(n div q) (x^(1/q))^(n mod q),
// within a few ulp of the exact power (tests/kernels_test.cpp) and several
// times cheaper than std::pow (glibc: cbrt ~64 instructions, pow ~125). Any other
// exponent falls back to std::pow(x, a). Two powers of one denominator share
// the root: from_root(x, root(x)).
#pragma once

#include <cmath>

#include <emmintrin.h>

#include "core/kernels/cbrt.hpp"

namespace usv {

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
// (tests/kernels_test.cpp).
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
  px = sig_pair_5_3(x);
  py = sig_pair_5_3(y);
}

}  // namespace usv
