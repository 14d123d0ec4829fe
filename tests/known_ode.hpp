// The known ODE solution shared by integrators_test.cpp and dp5_stepper_test.cpp.
#pragma once

#include <cmath>

#include "core/types.hpp"

namespace usv::test {

// Problem 1: y' = -y + sin t, y(0) = y0; y = (y0 + 1/2) e^-t + (sin t - cos t) / 2.
// Problem 2: the harmonic oscillator x' = w y, y' = -w x (2-D, rotation).
// Stacked into one 3-D non-autonomous system so that the stage times matter.
constexpr double kW = 1.3, kY0 = 2.0;

inline void rhs(double t, const StateVec& x, StateVec& dx) {
  dx[0] = -x[0] + std::sin(t);
  dx[1] = kW * x[2];
  dx[2] = -kW * x[1];
}

inline StateVec exact(double t) {
  StateVec x(3);
  x[0] = (kY0 + 0.5) * std::exp(-t) + 0.5 * (std::sin(t) - std::cos(t));
  x[1] = std::cos(kW * t);
  x[2] = -std::sin(kW * t);
  return x;
}

}  // namespace usv::test
