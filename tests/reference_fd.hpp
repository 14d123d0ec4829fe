// Shared by the reference tests: central finite differences of the position
// and the Taylor bounds of their error.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "references/reference.hpp"

namespace usv::reftest {

inline std::unique_ptr<Reference> make(const json& section) {
  return reference_registry().create(section, "reference", NoContext{}, "straight");
}

// Central differences of the position alone: 1st and 2nd on +-h, 3rd on +-h, +-2h.
struct Fd {
  double x1, y1, x2, y2, x3, y3;
};
inline Fd central(const Reference& r, double t, double h) {
  const RefPoint m2 = r.eval(t - 2 * h), m1 = r.eval(t - h), z = r.eval(t), p1 = r.eval(t + h), p2 = r.eval(t + 2 * h);
  Fd d;
  d.x1 = (p1.xd - m1.xd) / (2 * h);
  d.y1 = (p1.yd - m1.yd) / (2 * h);
  d.x2 = (p1.xd - 2 * z.xd + m1.xd) / (h * h);
  d.y2 = (p1.yd - 2 * z.yd + m1.yd) / (h * h);
  d.x3 = (p2.xd - 2 * p1.xd + 2 * m1.xd - m2.xd) / (2 * h * h * h);
  d.y3 = (p2.yd - 2 * p1.yd + 2 * m1.yd - m2.yd) / (2 * h * h * h);
  return d;
}

// Bounds of the derivatives that set the finite-difference error: the largest
// |position|, |p'''|, |p''''| and |p'''''| of the trajectory (per axis, the
// larger); M5 between knots only (p'''' may jump at a knot).
struct Bounds {
  double P, M3, M4, M5;
};

// Taylor's remainder in integral form bounds the error of each difference by
// the derivative after the one it estimates, wherever the stencil lies, knots
// included (p''' continuous, p'''' bounded):
//   |D1 - p'| <= h^2 M3 / 6,  |D2 - p''| <= h^2 M4 / 12,  |D3 - p'''| <= 3 h M4 / 4;
// on a stencil inside one polynomial piece (`smooth`) also |D3 - p'''| <= h^2 M5 / 4.
// Plus rounding, at most (1/h, 4/h^2, 3/h^3) eps P per difference (times 4 for margin).
inline void expect_derivatives(const Reference& r, double t, double h, const Bounds& b, bool smooth) {
  const double eps = 2.220446049250313e-16;
  const double tol1 = h * h * b.M3 / 6 + 4 * eps * b.P / h;
  const double tol2 = h * h * b.M4 / 12 + 16 * eps * b.P / (h * h);
  const double tol3 = (smooth ? std::min(0.75 * h * b.M4, 0.25 * h * h * b.M5) : 0.75 * h * b.M4) +
                      12 * eps * b.P / (h * h * h);
  const RefPoint a = r.eval(t);
  const Fd d = central(r, t, h);
  EXPECT_NEAR(d.x1, a.xd1, tol1) << "t = " << t;
  EXPECT_NEAR(d.y1, a.yd1, tol1) << "t = " << t;
  EXPECT_NEAR(d.x2, a.xd2, tol2) << "t = " << t;
  EXPECT_NEAR(d.y2, a.yd2, tol2) << "t = " << t;
  EXPECT_NEAR(d.x3, a.xd3, tol3) << "t = " << t;
  EXPECT_NEAR(d.y3, a.yd3, tol3) << "t = " << t;
}

// True when no knot lies within [t - w, t + w].
inline bool away_from_knots(double t, double w, const std::vector<double>& knots) {
  for (double k : knots)
    if (std::abs(t - k) <= w) return false;
  return true;
}

// The bounds of a trajectory, sampled every 5 ms from its analytic jerk (M4 from
// its first differences, M5 from its second differences away from the knots),
// with a margin of 1.5 for what the sampling misses.
inline Bounds sampled_bounds(const Reference& r, double t0, double t1, const std::vector<double>& knots) {
  Bounds b{0, 0, 0, 0};
  const double dt = 5e-3;
  RefPoint prev = r.eval(t0), cur = r.eval(t0 + dt);
  for (double t = t0 + dt; t <= t1; t += dt) {
    const RefPoint next = r.eval(t + dt);
    b.P = std::max({b.P, std::abs(cur.xd), std::abs(cur.yd)});
    b.M3 = std::max({b.M3, std::abs(cur.xd3), std::abs(cur.yd3)});
    b.M4 = std::max({b.M4, std::abs(cur.xd3 - prev.xd3) / dt, std::abs(cur.yd3 - prev.yd3) / dt});
    if (away_from_knots(t, 2 * dt, knots))
      b.M5 = std::max({b.M5, std::abs(next.xd3 - 2 * cur.xd3 + prev.xd3) / (dt * dt),
                       std::abs(next.yd3 - 2 * cur.yd3 + prev.yd3) / (dt * dt)});
    prev = cur;
    cur = next;
  }
  b.M3 *= 1.5;
  b.M4 *= 1.5;
  b.M5 *= 1.5;
  return b;
}

}  // namespace usv::reftest
