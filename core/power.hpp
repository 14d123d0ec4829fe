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
      case 3: return std::cbrt(x);
      case 4: return std::sqrt(std::sqrt(x));
      default: return x;
    }
  }
  // x^a given r = root(x).
  double from_root(double x, double r) const {
    if (q_ == 0) return std::pow(x, a_);
    double y;
    switch (rem_) {
      case 0: y = 1.0; break;
      case 1: y = r; break;
      case 2: y = r * r; break;
      default: y = r * r * r; break;
    }
    for (int i = 0; i < whole_; ++i) y *= x;
    return y;
  }
  double operator()(double x) const { return from_root(x, root(x)); }

 private:
  static constexpr int kMaxDen = 4, kMaxNum = 4;  // a <= 4
  static int gcd(int a, int b) { return b == 0 ? a : gcd(b, a % b); }
  void set(int n, int q) {
    q_ = q;
    whole_ = n / q;
    rem_ = n % q;
  }
  double a_;
  int q_ = 0;      // 0: std::pow
  int whole_ = 0;  // n div q
  int rem_ = 0;    // n mod q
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

}  // namespace usv
