// Reproducible random numbers: SplitMix64 (Steele, Lea & Flood, "Fast
// splittable pseudorandom number generators", OOPSLA 2014; the constants are
// those of Vigna's public-domain splitmix64.c) and our own uniform / normal
// transforms.
//
// Why not <random>: the engines are specified, but the distributions
// (std::uniform_real_distribution, std::normal_distribution, ...) are not --
// libstdc++, libc++ and MSVC give different numbers for the same engine. Here
// every step is written out, so a seed determines the same values everywhere:
//   * the 64-bit integer stream is exact integer arithmetic (bit-identical on
//     every platform);
//   * uniform() is an exact integer-to-double conversion (bit-identical);
//   * normal() is Marsaglia's polar method, which needs only +, *, /, sqrt
//     (IEEE correctly rounded) and std::log. The only platform dependence left
//     is std::log's last-ulp rounding (glibc's log is accurate to < 1 ulp, not
//     guaranteed correctly rounded); the simulator itself uses std::sin/cos, so
//     this is the same level of reproducibility as the rest of a run.
//
// SplitMix64 is counter-based: its n-th output is mix64(seed + (n+1) * gamma),
// a pure function of (seed, n). Independent streams for different consumers
// (disturbance channels, the bootstrap, ...) come from derive_seed(seed, stream),
// which hashes the pair; two derived streams overlap only if their hashed
// starting points fall within the number of draws of each other on the 2^64
// cycle (probability ~ draws / 2^64).
#pragma once

#include <cmath>
#include <cstdint>

namespace usv::rng {

// 2 pi, the range of a uniformly drawn phase.
inline constexpr double kTwoPi = 6.283185307179586476925286766559;

inline constexpr std::uint64_t kGamma = 0x9e3779b97f4a7c15ULL;  // 2^64 / golden ratio, odd

// The SplitMix64 output function (a bijection of 64-bit integers).
constexpr std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// The n-th output (n = 0, 1, ...) of SplitMix64 seeded with `seed`.
constexpr std::uint64_t splitmix64_at(std::uint64_t seed, std::uint64_t n) { return mix64(seed + (n + 1) * kGamma); }

// FNV-1a 64-bit hash of a C string: names a stream ("gauss_markov", ...).
constexpr std::uint64_t hash_name(const char* s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (; *s; ++s) h = (h ^ static_cast<unsigned char>(*s)) * 0x100000001b3ULL;
  return h;
}

// Starting state of the independent stream `stream` of the run seeded with `seed`.
constexpr std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream) {
  return mix64(mix64(seed + kGamma) ^ mix64(stream * kGamma + 0x632be59bd9b4e019ULL));
}
// Stream named `name`, sub-stream `index` (e.g. the channel).
constexpr std::uint64_t derive_seed(std::uint64_t seed, const char* name, std::uint64_t index = 0) {
  return derive_seed(seed, hash_name(name) + index);
}

// Top 53 bits -> [0, 1), exact (every value is a multiple of 2^-53).
constexpr double unit_interval(std::uint64_t x) { return static_cast<double>(x >> 11) * 0x1.0p-53; }

// A SplitMix64 generator: 8 bytes of state, the sequence is
// splitmix64_at(state0, 0), splitmix64_at(state0, 1), ...
class Rng {
 public:
  explicit constexpr Rng(std::uint64_t state) : state_(state) {}
  // Stream `name`/`index` of `seed` (see derive_seed).
  constexpr Rng(std::uint64_t seed, const char* name, std::uint64_t index = 0)
      : state_(derive_seed(seed, name, index)) {}

  constexpr std::uint64_t next_u64() {
    state_ += kGamma;
    return mix64(state_);
  }

  // Uniform on [0, 1).
  double uniform() { return unit_interval(next_u64()); }
  // Uniform on [a, b) (a + (b - a) u; returns a when a == b).
  double uniform(double a, double b) { return a + (b - a) * uniform(); }

  // Uniform integer in [0, n), n >= 1, without modulo bias (rejection of the
  // incomplete top block: at most n - 1 of 2^64 values are rejected).
  std::uint64_t below(std::uint64_t n) {
    const std::uint64_t threshold = (0 - n) % n;  // 2^64 mod n
    for (;;) {
      const std::uint64_t x = next_u64();
      if (x >= threshold) return x % n;
    }
  }

  // Standard normal, Marsaglia's polar method (Marsaglia & Bray 1964): draw
  // (u, v) uniform on the square [-1, 1)^2 until 0 < s = u^2 + v^2 < 1, return
  // u sqrt(-2 ln s / s). The second normal of the pair is discarded, so each
  // call consumes a whole number of (u, v) pairs and the generator needs no
  // cached state. Acceptance probability pi/4.
  double normal() {
    for (;;) {
      const double u = 2.0 * uniform() - 1.0;
      const double v = 2.0 * uniform() - 1.0;
      const double s = u * u + v * v;
      if (s > 0.0 && s < 1.0) return u * std::sqrt(-2.0 * std::log(s) / s);
    }
  }
  double normal(double mean, double sd) { return mean + sd * normal(); }

  constexpr std::uint64_t state() const { return state_; }

 private:
  std::uint64_t state_;
};

}  // namespace usv::rng
