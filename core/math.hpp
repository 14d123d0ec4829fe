// Scalar functions of the paper: sig^a, sat (eq. 32), fal (eq. 18), the
// shunting neuron (eq. 7). Header-only: they sit in the innermost loop.
#pragma once

#include <algorithm>
#include <cmath>

namespace usv {

inline double sign(double x) { return (x > 0) - (x < 0); }

// sig^a(x) = sign(x)|x|^a. std::pow of a negative base with a fractional
// exponent is NaN, hence the explicit sign (docs/mathematics.md, notation).
inline double sig(double x, double a) {
  if (x == 0.0) return 0.0;
  const double m = std::pow(std::fabs(x), a);
  return x > 0 ? m : -m;
}

// |x|^a, the even-numerator power x^(p/q-1) of the NTSM derivative (>= 0).
inline double abs_pow(double x, double a) { return x == 0.0 ? (a == 0.0 ? 1.0 : 0.0) : std::pow(std::fabs(x), a); }

// eq. 32: sat(x) = clamp(x/delta, -1, 1).
inline double sat(double x, double delta) { return std::clamp(x / delta, -1.0, 1.0); }

// sat with the reciprocal of delta formed once (a multiplication instead of a
// division on the critical path of the control law):
// x fl(1/delta) rounds twice, so within 3u relative of sat(x, delta) (u =
// 2^-53; tests/binn_modes_test.cpp). inv_delta = 1/delta must be finite
// (delta >= 2^-1024); BoundaryLayer below chooses.
inline double sat_reciprocal(double x, double inv_delta) { return std::clamp(x * inv_delta, -1.0, 1.0); }

// sat(x, delta) of eq. 32 for a delta fixed at construction: by the
// reciprocal when 1/delta is finite, by the quotient otherwise (a subnormal
// delta below 2^-1024, where 0 times an infinite reciprocal would be NaN).
class BoundaryLayer {
 public:
  explicit BoundaryLayer(double delta = 1.0)
      : delta_(delta), inv_(1.0 / delta), by_reciprocal_(std::isfinite(inv_)) {}
  double operator()(double x) const { return by_reciprocal_ ? sat_reciprocal(x, inv_) : sat(x, delta_); }

 private:
  double delta_, inv_;
  bool by_reciprocal_;
};

// eq. 18: fal(e, a, delta) = sig^a(e) for |e| > delta, e / delta^(1-a) otherwise.
inline double fal(double e, double a, double delta) {
  if (std::fabs(e) > delta) return sig(e, a);
  return e / std::pow(delta, 1.0 - a);
}

// eq. 7 / 29 / 39: X' = -A X + (B - X) f(in) - (D + X) g(in),
// f = max(in, 0), g = max(-in, 0). X stays in [-D, B].
// Only one of f, g is nonzero, so the rate is -A X + (B - X) in for in >= 0 and
// -A X + (D + X) in otherwise: the same value (the dropped term is an exact
// zero and -(D + X)(-in) = (D + X) in exactly), up to the sign of a zero result.
inline double shunting_rate(double A, double B, double D, double X, double in) {
  return -A * X + (in >= 0.0 ? B - X : D + X) * in;
}

// Steady state of eq. 7 for a constant input: X = (B f - D g) / (A + f + g).
inline double shunting_steady_state(double A, double B, double D, double in) {
  const double f = std::max(in, 0.0);
  const double g = std::max(-in, 0.0);
  return (B * f - D * g) / (A + f + g);
}

inline bool is_odd_positive(int n) { return n > 0 && n % 2 == 1; }

}  // namespace usv
