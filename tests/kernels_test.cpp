// The hot path's numerical kernels (core/kernels/), each against the plain
// computation it replaces or against long double where the plain form itself
// rounds: cbrt_positive within 1 ulp of cbrtl (0.51 ulp where it takes its
// one-division step); Power's root forms of |x|^a within a few ulp of powl
// and std::pow bit for bit where it falls back to it; sig(x, Power), sig_pair,
// sig_pair_5_3 and the two-lane sig_pair_5_3_two bit for bit the plain forms;
// fast_sincos within 2 ulp of sinl/cosl; VesselState::heading is fast_sincos
// of the current heading bit for bit; split_vessel_pairs moves the bits of
// six doubles from any offset into eta and nu unchanged.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "core/kernels/cbrt.hpp"
#include "core/kernels/pairs.hpp"
#include "core/kernels/power.hpp"
#include "core/kernels/sincos.hpp"
#include "core/math.hpp"
#include "core/types.hpp"
#include "float_bits.hpp"

namespace usv {
namespace {

using test::same_bits;
using test::sweep_inputs;
using test::ulp_distance;

TEST(KernelsPower, CbrtPositiveIsWithinOneUlpOfLongDoubleCbrtAndStdCbrtAtSpecialValues) {
  for (double x : sweep_inputs()) {
    const double exact = static_cast<double>(cbrtl(static_cast<long double>(x)));
    // Subnormals (and 0) go to glibc's cbrt, itself a few ulp from the exact root.
    EXPECT_LE(ulp_distance(cbrt_positive(x), exact), x >= std::numeric_limits<double>::min() ? 1 : 4) << "x=" << x;
  }
  const double inf = std::numeric_limits<double>::infinity();
  for (double x : {0.0, -0.0, inf, -8.0, 1e-310})
    EXPECT_TRUE(same_bits(cbrt_positive(x), std::cbrt(x))) << "x=" << x;
  EXPECT_TRUE(std::isnan(cbrt_positive(std::numeric_limits<double>::quiet_NaN())));
}

// cbrt_positive's Halley step with one division (core/kernels/cbrt.hpp): the
// numerator x - t^3 is formed exactly and t is within 2^-22 of the root, so
// the step's truncation is ~2^-66 relative and the result is the final
// addition t + t r rounded: within 0.5 ulp plus ~2^-12 ulp of the exact root
// (0.51 allowed) for x in [2^-1000, 2^1020); long double cbrtl is the ground
// (64-bit significand: its own error ~2^-11 of a double ulp).
TEST(KernelsPower, CbrtPositiveIsWithinHalfAnUlpOfTheExactRootWhereItTakesTheOneDivisionStep) {
  std::mt19937_64 g(13);
  std::uniform_real_distribution<double> m(1.0, 2.0);
  double worst = 0;
  for (int e = -1000; e < 1020; e += 1)
    for (int i = 0; i < 200; ++i) {
      const double x = std::ldexp(m(g), e);
      const double r = cbrt_positive(x);
      const long double exact = cbrtl(static_cast<long double>(x));
      const long double ulp = static_cast<long double>(std::nextafter(r, HUGE_VAL) - r);
      worst = std::max(worst, static_cast<double>(fabsl(static_cast<long double>(r) - exact) / ulp));
    }
  EXPECT_LE(worst, 0.51);
}

TEST(KernelsPower, RationalFormsAreWithinFourUlpOfTheExactPowerOverZeroTinyAndHugeInputs) {
  struct R {
    int n, q;
  };
  // The exponents in use (5/3, 1/3 of the sliding surfaces; 1/2 of fal) and their neighbours.
  for (R r : {R{1, 3}, R{2, 3}, R{4, 3}, R{5, 3}, R{7, 3}, R{1, 2}, R{3, 2}, R{5, 2}, R{1, 4}, R{3, 4}, R{5, 4},
              R{1, 1}, R{2, 1}, R{3, 1}, R{0, 1}, R{10, 6}}) {
    const Power p(r.n, r.q);
    ASSERT_NE(p.denominator(), 0) << r.n << "/" << r.q;  // a fast form, not std::pow
    const long double a = static_cast<long double>(r.n) / r.q;
    for (double x : sweep_inputs()) {
      const double exact = static_cast<double>(powl(static_cast<long double>(x), a));
      EXPECT_LE(ulp_distance(p(x), exact), 4) << "x=" << x << " a=" << r.n << "/" << r.q;
    }
    EXPECT_EQ(p(0.0), r.n == 0 ? 1.0 : 0.0);  // std::pow(0, a): 0 for a > 0, 1 for a = 0
    EXPECT_EQ(p(std::numeric_limits<double>::infinity()), r.n == 0 ? 1.0 : std::numeric_limits<double>::infinity());
  }
}

// std::pow(x, a) with a = n/q rounded to double is itself off the exact power by
// |ln x| |n/q - a| relative: the bound in ulp, plus 4 for the two roundings.
std::int64_t pow_tolerance(double x, int n, int q) {
  const long double da = std::fabs(static_cast<long double>(n) / q - static_cast<long double>(static_cast<double>(n) / q));
  return 4 + static_cast<std::int64_t>(std::ceil(std::fabs(std::log(x)) * da / std::numeric_limits<double>::epsilon()));
}

TEST(KernelsPower, FastFormsAgreeWithStdPowUpToItsRoundedExponentAtTheMagnitudesARunVisits) {
  struct R {
    int n, q;
  };
  for (R r : {R{1, 3}, R{5, 3}, R{1, 2}, R{1, 4}, R{3, 2}, R{2, 1}}) {
    const double a = static_cast<double>(r.n) / r.q;
    const Power p(a);  // recognised from the double
    EXPECT_NE(p.denominator(), 0) << a;
    for (double x : {1e-12, 1e-9, 1e-6, 0.003, 0.01, 0.3, 1.0, 2.5, 17.0, 1e4, 1e5, 1e6})
      EXPECT_LE(ulp_distance(p(x), std::pow(x, a)), pow_tolerance(x, r.n, r.q)) << "x=" << x << " a=" << a;
  }
}

TEST(KernelsPower, OtherExponentsFallBackToStdPowBitForBit) {
  // neso's 0.3, 0.2, 0.1, and 2 - 5/3 as a double (not exactly 1/3).
  for (double a : {0.3, 0.2, 0.1, 2.0 - 5.0 / 3, 0.7, 1.1}) {
    const Power p(a);
    EXPECT_EQ(p.denominator(), 0) << a;
    for (double x : sweep_inputs()) EXPECT_TRUE(same_bits(p(x), std::pow(x, a))) << "x=" << x << " a=" << a;
  }
  const Power large(7, 5);  // denominator beyond the fast forms
  EXPECT_EQ(large.denominator(), 0);
  EXPECT_TRUE(same_bits(large(2.0), std::pow(2.0, 7.0 / 5)));
}

TEST(KernelsPower, SigWithPowerIsOddZeroAtZeroAndAgreesWithSig) {
  struct R {
    int n, q;
  };
  for (R r : {R{1, 3}, R{5, 3}, R{1, 2}}) {
    const double a = static_cast<double>(r.n) / r.q;
    const Power p(a);
    for (double x : {1e-12, 1e-3, 0.2, 1.0, 3.7, 1e5}) {
      EXPECT_LE(ulp_distance(sig(x, p), sig(x, a)), pow_tolerance(x, r.n, r.q)) << "x=" << x << " a=" << a;
      EXPECT_TRUE(same_bits(sig(-x, p), -sig(x, p)));
    }
    EXPECT_TRUE(same_bits(sig(0.0, p), 0.0));
    EXPECT_TRUE(same_bits(sig(-0.0, p), 0.0));
  }
  const Power general(0.3);  // std::pow: sig bit for bit
  for (double x : {-2.0, -1e-4, 0.0, 1e-4, 2.0}) EXPECT_TRUE(same_bits(sig(x, general), sig(x, 0.3)));
}

TEST(KernelsPower, SigPairEqualsTheTwoSigsBitForBitSharingTheRootOrNot) {
  const Power a(5, 3), b(1, 3), c(0.3);
  for (double x : {-40.0, -1.5, -1e-7, 0.0, 2e-9, 0.25, 1.0, 12.0}) {
    const SigPair ab = sig_pair(x, a, b);  // one cbrt for both
    EXPECT_TRUE(same_bits(ab.first, sig(x, a)));
    EXPECT_TRUE(same_bits(ab.second, sig(x, b)));
    const SigPair ac = sig_pair(x, a, c);  // different denominators
    EXPECT_TRUE(same_bits(ac.first, sig(x, a)));
    EXPECT_TRUE(same_bits(ac.second, sig(x, c)));
  }
}

// fast_sincos (not bit-exact with glibc) against long double
// sinl/cosl, the independent ground. Bound: the fdlibm kernels are below 1 ulp
// on [-pi/4, pi/4], the Cody-Waite reduction adds < 2^-80 |n| absolute and
// the quadrant swap is exact, so within 2 ulp of the correctly rounded value
// except near the zeros (x near n pi/2), where the absolute error
// 2^-80 |n| <= 1e-19 for |x| <= 1e5 dominates the tiny result; beyond 1e5, NaN,
// inf: std::sin/std::cos bit for bit.
TEST(KernelsSinCos, FastSinCosIsWithin2UlpOfSinlCosl) {
  auto check = [](double x) {
    const SinCos f = fast_sincos(x);
    const double se = static_cast<double>(sinl(static_cast<long double>(x)));
    const double ce = static_cast<double>(cosl(static_cast<long double>(x)));
    const bool s_ok = ulp_distance(f.s, se) <= 2 || std::fabs(f.s - se) <= 1e-19;
    const bool c_ok = ulp_distance(f.c, ce) <= 2 || std::fabs(f.c - ce) <= 1e-19;
    EXPECT_TRUE(s_ok && c_ok) << "x=" << x << " sin " << f.s << " vs " << se << ", cos " << f.c << " vs " << ce;
    return s_ok && c_ok;
  };
  std::mt19937_64 rng(11);
  for (const double range : {1e-8, 0.7, 1.0, 4.0, 100.0, 1e4, 1e5}) {
    std::uniform_real_distribution<double> U(-range, range);
    for (int i = 0; i < 200000; ++i)
      if (!check(U(rng))) return;
  }
  for (int k = -63000; k <= 63000; k += 7) {  // around the multiples of pi/2 and pi/4
    for (const double base : {k * 1.5707963267948966, k * 1.5707963267948966 + 0.7853981633974483}) {
      double x = base;
      for (int d = 0; d < 3; ++d, x = std::nextafter(x, 1e9))
        if (!check(x) || !check(-x)) return;
    }
  }
  for (const double x : {0.0, -0.0, 1e-300, 5e-324, 1e5, 1.0000001e5, 1e300}) check(x);
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  for (const double x : {1.0000001e5, 1e300, inf, -inf, nan}) {
    const SinCos f = fast_sincos(x);
    EXPECT_TRUE(same_bits(f.s, std::sin(x)) || (std::isnan(f.s) && std::isnan(std::sin(x))));
    EXPECT_TRUE(same_bits(f.c, std::cos(x)) || (std::isnan(f.c) && std::isnan(std::cos(x))));
  }
  EXPECT_TRUE(same_bits(fast_sincos(-0.0).s, -0.0));
}

TEST(KernelsPower, SigPairFiveThirdsEqualsTheDispatchedSigPairBitForBit) {
  const Power a(5, 3), b(1, 3);
  std::vector<double> xs = sweep_inputs();
  const std::size_t n = xs.size();
  for (std::size_t i = 0; i < n; ++i) xs.push_back(-xs[i]);
  xs.push_back(-0.0);
  for (double x : xs) {
    const SigPair fast = sig_pair_5_3(x), plain = sig_pair(x, a, b);
    EXPECT_TRUE(same_bits(fast.first, plain.first)) << x;
    EXPECT_TRUE(same_bits(fast.second, plain.second)) << x;
  }
}

// The paired sig^(5/3), sig^(1/3) (binn_ntsm's two surfaces, the cube roots in
// one SSE2 pass) is the same operations lane by lane: bit for bit
// sig_pair_5_3 of each, for every pairing of fast-range and fallback inputs
// (0, subnormal, inf, NaN, negative).
TEST(KernelsPower, PairedSigPairsEqualTheSingleOnesBitForBit) {
  std::vector<double> xs = sweep_inputs();
  const std::size_t n = xs.size();
  for (std::size_t i = 0; i < n; ++i) xs.push_back(-xs[i]);
  xs.push_back(-0.0);
  xs.push_back(std::numeric_limits<double>::infinity());
  xs.push_back(std::numeric_limits<double>::quiet_NaN());
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> e(-300.0, 300.0);
  for (int i = 0; i < 20000; ++i) xs.push_back((i % 2 ? -1.0 : 1.0) * std::pow(10.0, e(rng)));
  auto same = [](double p, double q) { return same_bits(p, q) || (std::isnan(p) && std::isnan(q)); };
  for (std::size_t i = 0; i < xs.size(); ++i) {
    const double x = xs[i], y = xs[(i * 7 + 3) % xs.size()];
    SigPair px, py;
    sig_pair_5_3_two(x, y, px, py);
    const SigPair qx = sig_pair_5_3(x), qy = sig_pair_5_3(y);
    ASSERT_TRUE(same(px.first, qx.first) && same(px.second, qx.second)) << x;
    ASSERT_TRUE(same(py.first, qy.first) && same(py.second, qy.second)) << y;
  }
}


// VesselState::heading: cos psi, sin psi as fast_sincos bit for bit, whether
// formed by cache_heading() (the closed loop's stages) or afresh because eta[2]
// changed after (a state built field by field), and for the signed zeros,
// NaN and the default state (psi = +0: cos 1, sin +0).
TEST(KernelsSinCos, VesselStateHeadingIsFastSinCosOfItsCurrentPsiBitForBit) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const VesselState d;
  EXPECT_TRUE(same_bits(d.heading().c, 1.0) && same_bits(d.heading().s, 0.0));
  VesselState x;
  for (double psi : {0.0, 0.3, 0.3, -0.0, 0.0, -2.5, 1e6, 1e6, 3.141592653589793, nan, 0.3, -0.0, 0.7, -1.0}) {
    for (bool cached : {false, true}) {
      const double before = x.eta[2];
      x.eta[2] = psi;
      if (cached) x.cache_heading();
      const CosSin cs = x.heading();
      if (std::isnan(psi)) {
        EXPECT_TRUE(std::isnan(cs.c) && std::isnan(cs.s));
        continue;
      }
      const SinCos f = fast_sincos(psi);
      EXPECT_TRUE(same_bits(cs.c, f.c) && same_bits(cs.s, f.s)) << psi << " after " << before << " cached " << cached;
    }
  }
  const VesselState built(Vec3(1, 2, -0.0), Vec3(3, 4, 5));  // the constructor forms the pair
  EXPECT_TRUE(same_bits(built.heading().s, -0.0));
}

TEST(KernelsPairs, SplitVesselPairsMovesEverySixBitsUnchangedFromAnyOffset) {
  const double inf = std::numeric_limits<double>::infinity();
  const double vals[] = {1.5, -0.0, 0.0, 4.9e-324, -inf, std::numeric_limits<double>::quiet_NaN(), -2.5e300, 1e-310};
  alignas(16) double buf[16];
  for (int off = 0; off < 8; ++off) {  // even and odd offsets: aligned and unaligned packets
    for (int i = 0; i < 16; ++i) buf[i] = vals[(i + off) % 8];
    double eta[3] = {7, 7, 7}, nu[3] = {7, 7, 7};
    split_vessel_pairs(buf + off, eta, nu);
    for (int i = 0; i < 3; ++i) {
      EXPECT_TRUE(same_bits(eta[i], buf[off + i])) << "eta " << i << " offset " << off;
      EXPECT_TRUE(same_bits(nu[i], buf[off + 3 + i])) << "nu " << i << " offset " << off;
    }
  }
}

}  // namespace
}  // namespace usv
