// Bit-level comparisons of doubles for the tests of the hot path's kernels and
// of the bit-for-bit identities (same_bits, ulp_distance), and a sweep of
// inputs over every magnitude class.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

namespace usv::test {

inline std::int64_t ordered_bits(double x) {
  std::int64_t i;
  std::memcpy(&i, &x, sizeof i);
  return i < 0 ? std::numeric_limits<std::int64_t>::min() - i : i;  // monotone in x
}
// Distance in units in the last place (0 for equal values, +0 and -0 included).
inline std::int64_t ulp_distance(double a, double b) {
  if (a == b) return 0;
  const std::int64_t d = ordered_bits(a) - ordered_bits(b);
  return d < 0 ? -d : d;
}
inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Inputs from 0 over subnormals, tiny, moderate and huge magnitudes to DBL_MAX.
inline std::vector<double> sweep_inputs() {
  std::vector<double> xs = {0.0, std::numeric_limits<double>::denorm_min(), 1e-310,
                            std::numeric_limits<double>::min(), 1e-300, 1e-12, 1e-6, 0.01, 0.1, 0.5, 1.0,
                            2.0, 3.0, 8.0, 27.0, 1e3, 1e12, 1e100, 1e300, std::numeric_limits<double>::max()};
  std::mt19937_64 g(11);
  std::uniform_real_distribution<double> e(-1020, 1020), m(1, 2);
  for (int i = 0; i < 20000; ++i) xs.push_back(std::exp2(e(g)) * m(g));
  std::uniform_real_distribution<double> mid(-20, 20);  // the magnitudes a run visits
  for (int i = 0; i < 20000; ++i) xs.push_back(std::exp2(mid(g)) * m(g));
  return xs;
}

}  // namespace usv::test
