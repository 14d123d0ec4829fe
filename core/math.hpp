// Scalar functions of the paper: sig^a, sat (eq. 32), fal (eq. 18), the
// shunting neuron (eq. 7). Header-only: they sit in the innermost loop.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "core/fast_sincos.hpp"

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
// division on the critical path of the control law: fifth hot-path round):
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

// cos(psi) and sin(psi) of a heading, memoised per thread on the bits of psi.
// In one closed-loop stage the plant, the virtual law and the observer all
// rotate by the same measured heading: the first computes it (fast_sincos,
// within ~1 ulp of the exact values, no libm call on |psi| <= 1e5; since the
// third hot-path round no longer bit for bit std::cos, std::sin), the others
// get the same two doubles back; allocation-free and thread-safe (one memo per thread, constant-initialised).
struct CosSin {
  double c = 1.0, s = 0.0;
};
namespace detail {
struct HeadingMemo {
  std::uint64_t bits;
  CosSin cs;
};
// The bits of psi = 0.0 with its exact cos and sin: a valid entry from the start.
inline thread_local HeadingMemo heading_memo{0, CosSin{1.0, 0.0}};
// The fill of the memo on a miss, shared by both entries below.
[[gnu::always_inline]] inline CosSin heading_memo_fill(double psi, std::uint64_t bits) {
  const SinCos sc = fast_sincos(psi);  // within ~1 ulp of cos, sin (core/fast_sincos.hpp)
  heading_memo = HeadingMemo{bits, CosSin{sc.c, sc.s}};
  return heading_memo.cs;
}
// The miss out of line: the ~50 instructions of fast_sincos once per stage,
// while the hit stays a compare inlined into its callers (inlining the miss
// too made virtual_law too large to be inlined into the controllers).
[[gnu::noinline]] inline CosSin heading_cos_sin_miss(double psi, std::uint64_t bits) {
  return heading_memo_fill(psi, bits);
}
}  // namespace detail

inline CosSin heading_cos_sin(double psi) {
  std::uint64_t bits;
  std::memcpy(&bits, &psi, sizeof bits);
  if (bits != detail::heading_memo.bits) return detail::heading_cos_sin_miss(psi, bits);
  return detail::heading_memo.cs;
}

// heading_cos_sin with the miss inlined: for callers that are themselves out of
// line and small (an observer's add_input), where the call frame of the miss
// costs more than the code it adds. The same two doubles, bit for bit.
inline CosSin heading_cos_sin_inline_miss(double psi) {
  std::uint64_t bits;
  std::memcpy(&bits, &psi, sizeof bits);
  if (bits != detail::heading_memo.bits) return detail::heading_memo_fill(psi, bits);
  return detail::heading_memo.cs;
}

inline bool is_odd_positive(int n) { return n > 0 && n % 2 == 1; }

}  // namespace usv
