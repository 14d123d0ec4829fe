// Helpers shared by random_models_test.cpp and random_wave_test.cpp.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "disturbances/disturbance.hpp"

namespace usv::test {

inline constexpr double kPi = 3.141592653589793238462643383279502884;

inline std::unique_ptr<Disturbance> make(const json& j, std::uint64_t seed, double horizon = 0.0) {
  return disturbance_registry().create(j, "disturbance", DisturbanceContext{seed, horizon}, "none");
}

// Asserts rate(t) matches the central difference of eval(t) at `times`.
inline void expect_rate_matches_fd(const Disturbance& d, const std::vector<double>& times, double step,
                                   double rel_tol, const Vec3& scale) {
  for (double t : times) {
    const Vec3 fd = (d.eval(t + step) - d.eval(t - step)) / (2 * step);
    const Vec3 r = d.rate(t);
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(r[c], fd[c], rel_tol * scale[c]) << "channel " << c << " at t = " << t;
  }
}

inline std::string error_of(const json& j) {
  try {
    make(j, 1);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace usv::test
