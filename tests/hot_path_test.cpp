// The independent ground of the hot path's speed tricks (issue 11, "a leaner
// hot path"): each fast form is checked against the plain computation it
// replaces, or against long double where the plain form itself rounds.
//  - core/power.hpp: Power's sqrt/cbrt forms of |x|^a within a few ulp of the
//    exact power (powl), std::pow bit for bit where it falls back to it;
//    cbrt_positive within 1 ulp of cbrtl; sig(x, Power) and sig_pair;
//    sig_pair_5_3 equals sig_pair with Power(5, 3), Power(1, 3) bit for bit;
//    cbrt_positive_pair and sig_pair_5_3_two equal the single ones bit for bit.
//  - core/math.hpp: heading_cos_sin is fast_sincos bit for bit whatever the
//    memo held before; core/fast_sincos.hpp (third round, not bit-exact with
//    glibc) within 2 ulp of sinl/cosl.
//  - SinusoidsDisturbance::eval (one sincos per distinct angle) equals the
//    term-by-term channel sums bit for bit.
//  - virtual_law's factored corrected eq. 38 (third round, not bit-exact)
//    within a stated rounding bound of eq38_brackets in long double.
//  - SinusoidsGridEvaluator (the angle-addition recurrence on RK4's stage
//    times, third round: not bit-exact) stays within a derived bound of eval(t)
//    and of long double sinl/cosl over full 200 s runs, and within a few ulp of
//    it at its anchors and at off-grid times.
//  - The closed-loop derivative through TimeInputCache and the heading memo
//    equals the plain ClosedLoop::derivative(t, ...) bit for bit at recorded
//    states, whatever was evaluated before.
//  - ClosedLoop::derivative's fused RK-stage path (nothing recorded) equals the
//    recorded node path, control() then plant_derivative(), bit for bit.
//  - rk4_step_to's fixed-size updates (lengths 16 and 18) equal the dynamic-size
//    step bit for bit, and so do Rk4Stepper's steps (virtual or on the final
//    system type) over a grid; SinusoidsDisturbance's term-by-term fallback (beyond its
//    flat arrays) equals the channel sums.
//  - experiments/sim/state_checks.hpp: the SSE2 run-loop checks equal the scalar
//    predicates (|x_i| <= lim for all i; allFinite) on NaN, inf, bounds, every
//    length and every position of the offending entry.
//  - Fifth round: vessel_state and core/fresh_load.hpp's loads at the width of
//    the stores move the bits of every class of double unchanged.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "controllers/controller.hpp"
#include "controllers/virtual_control.hpp"
#include "controllers/yaw_channel.hpp"
#include "core/fresh_load.hpp"
#include "core/math.hpp"
#include "core/power.hpp"
#include "disturbances/sinusoids.hpp"
#include "benchmarks/bench_states.hpp"
#include "experiments/sim/closed_loop.hpp"
#include "experiments/sim/state_checks.hpp"
#include "integrators/rk4.hpp"
#include "observers/eso_common.hpp"
#include "plants/vessel.hpp"

namespace usv {
namespace {

std::int64_t ordered_bits(double x) {
  std::int64_t i;
  std::memcpy(&i, &x, sizeof i);
  return i < 0 ? std::numeric_limits<std::int64_t>::min() - i : i;  // monotone in x
}
// Distance in units in the last place (0 for equal values, +0 and -0 included).
std::int64_t ulp_distance(double a, double b) {
  if (a == b) return 0;
  const std::int64_t d = ordered_bits(a) - ordered_bits(b);
  return d < 0 ? -d : d;
}
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Inputs from 0 over subnormals, tiny, moderate and huge magnitudes to DBL_MAX.
std::vector<double> sweep_inputs() {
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

TEST(HotPathPower, CbrtPositiveIsWithinOneUlpOfLongDoubleCbrtAndStdCbrtAtSpecialValues) {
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

// Fourth round, inexact: M^-1 as reciprocals formed once (the plant's nu',
// the ESOs' F1^ and input term, binn_ntsm's model v' and u'), and the ESOs'
// J' nu^ as r S z2^ (J J^T = I). Ground: eq. 3 / eq. 16-17 in long double in
// the printed form (divisions, J' nu^ through nu^ = J^T z2^). Bound: each
// result is a sum of at most ~8 products, each rounded a few times (the
// reciprocal once more, and the rotations' c^2 + s^2 = 1 within ~4 u), so
// |error| <= 16 u S / m with S the sum of the magnitudes of the numerator's
// terms (times |c|, |s| <= 1 where rotated).
TEST(HotPathReciprocals, PlantObserverAndYawModelsAreEq3AndEq16WithinRounding) {
  constexpr long double u = 0x1p-53L;
  std::mt19937_64 g(17);
  std::uniform_real_distribution<double> ang(-7, 7), vel(-12, 12), rate(-0.5, 0.5), force(-3e6, 3e6), pos(-50, 50);
  VesselParams p;
  p.m11 = 1.2e5 * 1.1;  // a perturbed plant: not the nominal one
  const Vessel vessel(p);
  const eso::Model model(p);
  const YawConstants k(p);
  using L = long double;
  for (int i = 0; i < 20000; ++i) {
    VesselState x;
    x.eta = {pos(g), pos(g), ang(g)};
    x.nu = {vel(g), vel(g) * 0.2, rate(g)};
    const Vec3 tau{force(g), 0.0, force(g) * 30}, tau_d{force(g) * 0.01, force(g) * 0.01, force(g) * 0.3};
    const L uu = x.nu[0], vv = x.nu[1], rr = x.nu[2];
    // Plant, eq. 3.
    Vec3 eta_dot, nu_dot;
    vessel.derivative(x, tau, tau_d, eta_dot, nu_dot);
    const L n0[] = {p.m22 * vv * rr, -p.d11 * uu, tau[0], tau_d[0]};
    const L n1[] = {-p.m11 * uu * rr, -p.d22 * vv, tau_d[1]};
    const L n2[] = {(L(p.m11) - p.m22) * uu * vv, -p.d33 * rr, tau[2], tau_d[2]};
    auto check = [&](double got, const L* t, int n, double m, const char* what) {
      L sum = 0, mag = 0;
      for (int j = 0; j < n; ++j) sum += t[j], mag += fabsl(t[j]);
      const L err = fabsl(static_cast<L>(got) - sum / m), bound = 16 * u * mag / m + 1e-300L;
      EXPECT_LE(err, bound) << what << " i=" << i;
      return err <= bound;
    };
    if (!check(nu_dot[0], n0, 4, p.m11, "nu_dot u") || !check(nu_dot[1], n1, 3, p.m22, "nu_dot v") ||
        !check(nu_dot[2], n2, 4, p.m33, "nu_dot r"))
      return;
    // binn_ntsm's model v', u' (yaw_channel with YawConstants) against the divided forms.
    DisturbanceEstimate dh;
    dh.tau_d_hat = tau_d;
    const L v0[] = {-p.m11 * uu * rr, -p.d22 * vv, tau_d[1]};
    if (!check(yaw_v_dot(p, k, x, dh), v0, 3, p.m22, "model v'")) return;
    // ESO: F1^ = J' nu^ + J M^-1 (-C(nu) nu^ - D nu^), nu^ = J^T z2^ (eq. 16-17).
    const CosSin cs = heading_cos_sin(x.eta[2]);
    double xo[9];
    for (double& z : xo) z = vel(g);
    double F1[3];
    eso::f1_hat(model, x, cs.c, cs.s, xo, F1);
    const L c = cs.c, sn = cs.s, z2x = xo[3], z2y = xo[4], z2r = xo[5];
    const L uh = c * z2x + sn * z2y, vh = -sn * z2x + c * z2y, rh = z2r;
    const L b0 = (p.m22 * vv * rh - p.d11 * uh) / p.m11, b1 = (-p.m11 * uu * rh - p.d22 * vh) / p.m22;
    const L b2 = (-p.m22 * vv * uh + p.m11 * uu * vh - p.d33 * rh) / p.m33;
    const L F[3] = {rr * (-sn * uh - c * vh) + c * b0 - sn * b1, rr * (c * uh - sn * vh) + sn * b0 + c * b1, b2};
    const L mag0 = (fabsl(p.m22 * vv * rh) + fabsl(p.d11 * uh)) / p.m11, mag1 = (fabsl(p.m11 * uu * rh) + fabsl(p.d22 * vh)) / p.m22;
    const L magJ = fabsl(rr) * (fabsl(z2x) + fabsl(z2y));
    const L mag[3] = {magJ + mag0 + mag1, magJ + mag0 + mag1,
                      (fabsl(p.m22 * vv * uh) + fabsl(p.m11 * uu * vh) + fabsl(p.d33 * rh)) / p.m33};
    for (int j = 0; j < 3; ++j) {
      ASSERT_LE(fabsl(F1[j] - F[j]), 16 * u * mag[j] + 1e-300L) << "F1[" << j << "] i=" << i;
    }
    // ESO input term F2 tau = J M^-1 tau.
    double add[9] = {};
    eso::add_input(model, x, tau, add);
    const L a0 = L(tau[0]) / p.m11, a1 = L(tau[1]) / p.m22;
    ASSERT_LE(fabsl(add[3] - (c * a0 - sn * a1)), 8 * u * (fabsl(a0) + fabsl(a1)) + 1e-300L);
    ASSERT_LE(fabsl(add[4] - (sn * a0 + c * a1)), 8 * u * (fabsl(a0) + fabsl(a1)) + 1e-300L);
    ASSERT_LE(fabsl(add[5] - L(tau[2]) / p.m33), 4 * u * fabsl(L(tau[2]) / p.m33) + 1e-300L);
  }
}

// The fourth round's Halley step with one division (core/power.hpp): the
// numerator x - t^3 is formed exactly and t is within 2^-22 of the root, so
// the step's truncation is ~2^-66 relative and the result is the final
// addition t + t r rounded: within 0.5 ulp plus ~2^-12 ulp of the exact root
// (0.51 allowed) for x in [2^-1000, 2^1020); long double cbrtl is the ground
// (64-bit significand: its own error ~2^-11 of a double ulp).
TEST(HotPathPower, CbrtPositiveIsWithinHalfAnUlpOfTheExactRootWhereItTakesTheOneDivisionStep) {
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

TEST(HotPathPower, RationalFormsAreWithinFourUlpOfTheExactPowerOverZeroTinyAndHugeInputs) {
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

TEST(HotPathPower, FastFormsAgreeWithStdPowUpToItsRoundedExponentAtTheMagnitudesARunVisits) {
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

TEST(HotPathPower, OtherExponentsFallBackToStdPowBitForBit) {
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

TEST(HotPathPower, SigWithPowerIsOddZeroAtZeroAndAgreesWithSig) {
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

TEST(HotPathPower, SigPairEqualsTheTwoSigsBitForBitSharingTheRootOrNot) {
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

TEST(HotPathHeading, MemoisedCosSinIsFastSinCosBitForBitWhateverTheMemoHeld) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // Repeats (memo hits), changes (misses), the signed zeros and NaN.
  // Both entries, interleaved: heading_cos_sin_inline_miss shares the memo.
  int k = 0;
  for (double psi : {0.0, 0.3, 0.3, -0.0, 0.0, -2.5, 1e6, 1e6, 3.141592653589793, nan, 0.3, -0.0, -0.0, 0.7, 0.7,
                     -1.0, -1.0, 0.0}) {
    const CosSin cs = (k++ % 3 == 1) ? heading_cos_sin_inline_miss(psi) : heading_cos_sin(psi);
    if (std::isnan(psi)) {
      EXPECT_TRUE(std::isnan(cs.c) && std::isnan(cs.s));
      continue;
    }
    const SinCos f = fast_sincos(psi);
    EXPECT_TRUE(same_bits(cs.c, f.c)) << psi;
    EXPECT_TRUE(same_bits(cs.s, f.s)) << psi;
  }
  EXPECT_TRUE(same_bits(heading_cos_sin(0.0).c, 1.0) && same_bits(heading_cos_sin(0.0).s, 0.0));
}

// fast_sincos (third round, not bit-exact with glibc) against long double
// sinl/cosl, the independent ground. Bound: the fdlibm kernels are below 1 ulp
// on [-pi/4, pi/4], the Cody-Waite reduction adds < 2^-80 |n| absolute and
// the quadrant swap is exact, so within 2 ulp of the correctly rounded value
// except near the zeros (x near n pi/2), where the absolute error
// 2^-80 |n| <= 1e-19 for |x| <= 1e5 dominates the tiny result; beyond 1e5, NaN,
// inf: std::sin/std::cos bit for bit.
TEST(HotPathHeading, FastSinCosIsWithin2UlpOfSinlCosl) {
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

// virtual_law factors the corrected eq. 38 as ax' = xd'' - (k1/L)(xe' - xe P),
// P = (xe xe' + ye ye')/L^2 (likewise ay'). Ground: the unfactored
// eq38_brackets in long double on virtual_law's own xe, ye, xe', ye'. Bound:
// each of the ~8 roundings on the path of a term is relative (u = 2^-53) to
// that term, so |error| <= 16 u S with S the sum of the magnitudes of the
// terms, S = |xd''| + (k1/L)(|xe'| + |xe| (|xe xe'| + |ye ye'|)/L^2) (y likewise);
// ax, ay = xd' - (k/L) xe within 4 u (|xd'| + |k xe / L|).
TEST(HotPathVirtualLaw, FactoredEq38IsTheBracketsWithinRounding) {
  constexpr double u = 0x1p-53;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pos(-300.0, 300.0), vel(-15.0, 15.0), acc(-2.0, 2.0), ang(-7.0, 7.0);
  for (const double k2 : {1.3, 0.4}) {
    VirtualLawGains g;
    g.k1 = 1.3;
    g.k2 = k2;
    g.D = 5.0;
    for (int i = 0; i < 100000; ++i) {
      VesselState x;
      x.eta = Vec3(pos(rng), pos(rng), ang(rng));
      x.nu = Vec3(vel(rng), vel(rng), acc(rng));
      if (i % 10 == 0) x.eta[0] = x.eta[1] = 0.0;  // at the reference: L^2 = D
      RefPoint ref;
      ref.xd = pos(rng) * 0.01;
      ref.yd = pos(rng) * 0.01;
      ref.xd1 = vel(rng);
      ref.yd1 = vel(rng);
      ref.xd2 = acc(rng);
      ref.yd2 = acc(rng);
      const VirtualLaw w = virtual_law(g, x, ref);
      using LD = long double;
      LD ax_dot, ay_dot;
      eq38_brackets<LD>(w.xe, w.ye, w.xe_dot, w.ye_dot, ref.xd2, ref.yd2, g, ax_dot, ay_dot);
      const LD L = std::sqrt(static_cast<LD>(w.xe) * w.xe + static_cast<LD>(w.ye) * w.ye + g.D);
      const double q = (std::fabs(w.xe * w.xe_dot) + std::fabs(w.ye * w.ye_dot)) / (w.L * w.L);
      const double Sx = std::fabs(ref.xd2) + g.k1 / w.L * (std::fabs(w.xe_dot) + std::fabs(w.xe) * q);
      const double Sy = std::fabs(ref.yd2) + g.k2 / w.L * (std::fabs(w.ye_dot) + std::fabs(w.ye) * q);
      ASSERT_LE(std::fabs(w.ax_dot - static_cast<double>(ax_dot)), 16 * u * Sx) << i;
      ASSERT_LE(std::fabs(w.ay_dot - static_cast<double>(ay_dot)), 16 * u * Sy) << i;
      const double ax = static_cast<double>(ref.xd1 - g.k1 * w.xe / L);
      const double ay = static_cast<double>(ref.yd1 - g.k2 * w.ye / L);
      ASSERT_LE(std::fabs(w.ax - ax), 4 * u * (std::fabs(ref.xd1) + std::fabs(g.k1 * w.xe / w.L))) << i;
      ASSERT_LE(std::fabs(w.ay - ay), 4 * u * (std::fabs(ref.yd1) + std::fabs(g.k2 * w.ye / w.L))) << i;
    }
  }
}

TEST(HotPathDisturbance, SharedAngleSinusoidsEqualTheTermByTermChannelSumsBitForBit) {
  // eq. 50 (paper_circle) plus a repeated angle within one channel, a phase and a bias.
  std::array<SinusoidChannel, 3> ch;
  ch[0].scale = 1e5;
  ch[0].terms = {{1.0, 0.2, 0.0, false}, {1.0, 0.5, 0.0, true}, {0.5, 0.5, 0.0, false}};
  ch[1].scale = 1e4;
  ch[1].bias = 3.0;
  ch[1].terms = {{1.0, 0.1, 0.0, false}, {1.0, 0.4, 0.7, true}};
  ch[2].scale = 1e6;
  ch[2].terms = {{1.0, 0.5, 0.0, false}, {1.0, 0.3, 0.0, true}, {2.0, 0.4, 0.7, false}};
  const SinusoidsDisturbance d(ch);
  for (int i = 0; i <= 4000; ++i) {
    const double t = i * 0.0505;
    const Vec3 v = d.eval(t);
    for (int c = 0; c < 3; ++c) EXPECT_TRUE(same_bits(v[c], ch[c].eval(t))) << "t=" << t << " channel " << c;
  }
}

// The recurrence against direct evaluation over a full run of RK4's stage-time
// sequence t_n = n dt, t_n + dt/2 (each distinct time once, in order, as
// TimeInputCache asks), step h = dt/2. Bound, per unit amplitude of a term
// (u = 2^-53 = 1.1e-16):
//  - the anchor: glibc's sin, cos within 1 ulp: <= 2u;
//  - each recurrence step: (sin, cos)(omega h) within 1 ulp each, so the
//    matrix is a rotation up to 2u per entry, and the 4 products and 2 sums
//    round by <= 2u of |(s, c)| ~ 1 per component: <= 6u of norm per step;
//    over at most kReanchor = 1024 steps (first order, linear growth) <= 6.2e3 u;
//  - the time: the recurrence sits at t_a + k h exactly, the caller's t at its
//    rounded n dt + dt/2, within kTimeTol (|t| + h) = 16u (|t| + h) by the
//    acceptance test: an angle error <= omega 16u (|t| + h) <= 0.5 * 16u * 200.1 = 1.6e3 u
//    for omega <= 0.5, t <= 200;
//  - eval's own angle omega t + phase rounds by <= u |omega t| <= 100 u.
// Sum ~ 8e3 u = 9e-13 < 1e-12: |tau_c - eval_c| <= 1e-12 scale_c sum_k |a_k| (+ the
// few-ulp rounding of the sums with scale amplitude folded, covered by the same margin), and the same
// bound plus eval's 1-ulp terms against long double sinl/cosl.
TEST(HotPathDisturbance, GridRecurrenceStaysWithinItsBoundOfDirectEvaluationOverFullRuns) {
  std::array<SinusoidChannel, 3> ch;  // eq. 49 (paper_straight) and eq. 50's 0.4 t + 0.7 with a bias
  ch[0].scale = 1e3;
  ch[0].terms = {{1.0, 0.2, 0.0, false}, {1.0, 0.5, 0.0, true}};
  ch[1].scale = 1e2;
  ch[1].bias = 3.0;
  ch[1].terms = {{1.0, 0.1, 0.0, false}, {2.0, 0.4, 0.7, true}};
  ch[2].scale = 1e4;
  ch[2].terms = {{1.0, 0.5, 0.0, false}, {1.0, 0.3, 0.0, true}};
  const SinusoidsDisturbance d(ch);
  double weight[3];
  for (int c = 0; c < 3; ++c) {
    weight[c] = 0.0;
    for (const auto& k : ch[c].terms) weight[c] += std::fabs(k.amplitude);
    weight[c] *= ch[c].scale;
  }
  auto exact = [&](int c, double t) {  // long double, term by term
    long double sum = 0.0L;
    for (const auto& k : ch[c].terms) {
      const long double th = static_cast<long double>(k.omega) * t + k.phase;
      sum += k.amplitude * (k.cosine ? cosl(th) : sinl(th));
    }
    return static_cast<double>(ch[c].bias + ch[c].scale * sum);
  };
  for (const double dt : {1e-3, 1e-2}) {
    const double t_final = 200.0;
    const long n_end = std::lround(t_final / dt);
    auto ev = d.grid_evaluator(0.5 * dt);
    ASSERT_NE(ev, nullptr);
    auto* g = dynamic_cast<SinusoidsGridEvaluator*>(ev.get());
    ASSERT_NE(g, nullptr);
    double worst[3] = {0, 0, 0}, worst_exact[3] = {0, 0, 0};
    long calls = 0;
    for (long n = 0; n <= n_end; ++n) {
      const double tn = static_cast<double>(n) * dt;  // the Rk4Stepper's node times
      for (const double t : {tn, tn + 0.5 * dt}) {
        if (t > t_final) break;
        const Vec3 a = ev->eval(t), b = d.eval(t);
        ++calls;
        for (int c = 0; c < 3; ++c) {
          worst[c] = std::max(worst[c], std::fabs(a[c] - b[c]) / weight[c]);
          if (n % 97 == 0) worst_exact[c] = std::max(worst_exact[c], std::fabs(a[c] - exact(c, t)) / weight[c]);
        }
      }
    }
    for (int c = 0; c < 3; ++c) {
      EXPECT_LE(worst[c], 1e-12) << "dt=" << dt << " channel " << c;
      EXPECT_LE(worst_exact[c], 1e-12 + 4e-16) << "dt=" << dt << " channel " << c;
    }
    // Not vacuous: all but the anchors (one per kReanchor steps) went through the recurrence.
    EXPECT_EQ(g->anchors() + g->advances(), calls);
    EXPECT_LE(g->anchors(), calls / SinusoidsGridEvaluator::kReanchor + 1);
  }
  // Off the grid (other steps, backwards, repeats): an anchor each time, glibc's
  // sin and cos as in eval(t); only the sums differ (scale amplitude_k folded,
  // another order): a few u of scale sum |amplitude| (+ u |bias|).
  auto ev = d.grid_evaluator(5e-4);
  auto* g = dynamic_cast<SinusoidsGridEvaluator*>(ev.get());
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(0.0, 200.0);
  for (int i = 0; i < 2000; ++i) {
    const double t = U(rng);
    const Vec3 a = ev->eval(t), b = d.eval(t);
    for (int c = 0; c < 3; ++c)
      EXPECT_LE(std::fabs(a[c] - b[c]), 1e-15 * weight[c] + 4e-16 * std::fabs(ch[c].bias)) << "t=" << t << " channel " << c;
  }
  EXPECT_EQ(g->anchors(), 2000);
}

TEST(HotPathClosedLoop, CachedInputsAndMemoisedHeadingGiveThePlainDerivativeBitForBitAtRecordedStates) {
  for (const char* name : {"paper_straight", "paper_circle"}) {
    json j = paper_scenario_json(name);
    j["simulation"]["t_final"] = 10.0;
    const BenchLoop bl(j);
    const ClosedLoop& loop = *bl.loop;
    const RecordedStates rs = record_states(loop, 50);
    ASSERT_GT(rs.size(), 10u) << name;
    TimeInputCache cache(loop);
    StateVec plain(loop.size()), cached(loop.size()), other(loop.size());
    for (std::size_t i = 0; i < rs.size(); ++i) {
      const double t = rs.t[i];
      const StateVec& x = rs.x[i];
      heading_cos_sin(x[2] + 1.0);  // the memo holds another heading
      loop.derivative(t, x, plain);
      // The cache filled at t by another state, the memo by this state's heading.
      const StateVec& y = rs.x[(i + 1) % rs.size()];
      loop.derivative(cache.at(t), y, other);
      heading_cos_sin(x[2]);
      loop.derivative(cache.at(t), x, cached);
      for (int k = 0; k < loop.size(); ++k)
        ASSERT_TRUE(same_bits(plain[k], cached[k])) << name << " t=" << t << " entry " << k;
      const TimeInputs& in = cache.at(t);
      const TimeInputs fresh = loop.time_inputs(t);
      EXPECT_TRUE(same_bits(in.ref.xd, fresh.ref.xd) && same_bits(in.ref.yd2, fresh.ref.yd2));
      for (int c = 0; c < 3; ++c) EXPECT_TRUE(same_bits(in.tau_d[c], fresh.tau_d[c]));
    }
  }
}

// Every registered controller (binn_ntsm in its three derivative modes):
// the stage path calls Controller::compute_stage, the node paths compute().
TEST(HotPathClosedLoop, FusedStageDerivativeEqualsTheRecordedNodePathBitForBit) {
  std::vector<std::pair<std::string, json>> cases;
  for (const char* name : {"paper_straight", "paper_circle"}) {
    for (const char* mode : {"binn", "exact", "filtered"}) {
      json j = paper_scenario_json(name);
      j["controller"]["derivatives"] = mode;
      cases.emplace_back(std::string(name) + "/binn_ntsm." + mode, j);
    }
    for (const auto& [type, doc] : controller_registry().list()) {
      if (type == "binn_ntsm") continue;
      json j = paper_scenario_json(name);
      j["controller"] = json{{"type", type}};
      cases.emplace_back(std::string(name) + "/" + type, j);
    }
  }
  ASSERT_GE(cases.size(), 10u);
  for (auto& [name, j] : cases) {
    j["simulation"]["t_final"] = 10.0;
    const BenchLoop bl(j);
    const ClosedLoop& loop = *bl.loop;
    const RecordedStates rs = record_states(loop, 50);
    ASSERT_GT(rs.size(), 10u) << name;
    StateVec stage(loop.size()), node(loop.size()), parts(loop.size());
    for (std::size_t i = 0; i < rs.size(); ++i) {
      const double t = rs.t[i];
      const StateVec& x = rs.x[i];
      const TimeInputs in = loop.time_inputs(t);
      stage.setConstant(std::numeric_limits<double>::quiet_NaN());  // every entry must be written
      loop.derivative(in, x, stage);
      StepInfo info;
      loop.derivative(in, x, node, nullptr, &info);
      parts.setZero();
      const Vec3 tau = loop.control(in, x, parts);
      loop.plant_derivative(in, x, tau, parts);
      for (int k = 0; k < loop.size(); ++k) {
        ASSERT_TRUE(same_bits(stage[k], node[k])) << name << " t=" << t << " entry " << k;
        ASSERT_TRUE(same_bits(stage[k], parts[k])) << name << " t=" << t << " entry " << k;
      }
    }
  }
}

// A nonlinear, state-coupled right-hand side, so that every stage matters.
void test_rhs(double t, const StateVec& y, StateVec& dy) {
  dy.resize(y.size());
  for (int i = 0; i < y.size(); ++i) dy[i] = std::sin(t + y[i]) - 0.3 * y[(i + 1) % y.size()] * y[i];
}

TEST(HotPathRk4, FixedSizeUpdatesEqualTheDynamicSizeStepBitForBit) {
  std::mt19937_64 g(7);
  std::uniform_real_distribution<double> u(-3, 3);
  for (int n : {16, 17, 18}) {  // 17: the dynamic form itself
    for (int trial = 0; trial < 200; ++trial) {
      StateVec x(n), k1(n), fast(n), plain(n);
      for (int i = 0; i < n; ++i) x[i] = u(g);
      const double t = trial * 1e-3, h = 1e-3 * (1 + trial % 7);
      test_rhs(t, x, k1);
      Rk4Workspace<StateVec> w1(n), w2(n);
      rk4_step_to(test_rhs, t, h, t + h, x, k1, w1, fast);
      detail::rk4_step_dynamic(test_rhs, t, h, t + h, x, k1, w2, plain);
      for (int i = 0; i < n; ++i) ASSERT_TRUE(same_bits(fast[i], plain[i])) << "n=" << n << " entry " << i;
      StateVec y = x;  // in place (out is x itself)
      rk4_step(test_rhs, t, h, y, k1, w1);
      for (int i = 0; i < n; ++i) ASSERT_TRUE(same_bits(y[i], plain[i])) << "n=" << n << " in place, entry " << i;
    }
  }
}

// Fifth round: loads at the width of the stores (core/fresh_load.hpp) move the
// same bits: vessel_state's three packets, fresh_load, fresh_load_pair, on
// values of every class (signed zeros, subnormals, infinities, a NaN payload).
TEST(HotPathFreshLoads, VesselStateAndFreshLoadsMoveTheBitsUnchanged) {
  const double nan_payload = [] {
    const std::uint64_t b = 0x7ff8000000000123ull;
    double d;
    std::memcpy(&d, &b, sizeof d);
    return d;
  }();
  const double vals[] = {1.5, -0.0, 0.0, 4.9e-324, -std::numeric_limits<double>::infinity(), nan_payload,
                         -2.5e300, 3.14159, 1e-310};
  for (int shift = 0; shift < 9; ++shift) {
    StateVec x(18);
    for (int i = 0; i < 18; ++i) x[i] = vals[(i + shift) % 9];
    const VesselState vs = vessel_state(x);
    for (int i = 0; i < 3; ++i) {
      ASSERT_TRUE(same_bits(vs.eta[i], x[i])) << "eta " << i << " shift " << shift;
      ASSERT_TRUE(same_bits(vs.nu[i], x[3 + i])) << "nu " << i << " shift " << shift;
    }
    for (int i = 0; i < 18; ++i) ASSERT_TRUE(same_bits(fresh_load(x.data() + i), x[i])) << i;
#if defined(__SSE2__)
    for (int i = 0; i + 1 < 18; ++i) {
      double pair[2];
      _mm_storeu_pd(pair, fresh_load_pair(x.data() + i));
      ASSERT_TRUE(same_bits(pair[0], x[i]) && same_bits(pair[1], x[i + 1])) << i;
    }
#endif
  }
}

// test_rhs as an OdeSystem, final (as the run loop's ContinuousModel is).
class TestSystem final : public OdeSystem {
 public:
  void derivative(double t, const StateVec& x, StateVec& dx) const override { test_rhs(t, x, dx); }
};

TEST(HotPathRk4, StepperOnTheFinalSystemTypeEqualsDynamicSizeStepsOnItsGridBitForBit) {
  // Rk4Stepper's own fixed-length dispatch, through step() (virtual calls) and
  // step_on() (the system's final type), against rk4_step_dynamic from node to
  // node of the grid t_n = n dt.
  std::mt19937_64 g(9);
  std::uniform_real_distribution<double> u(-3, 3);
  const TestSystem sys;
  for (int n : {16, 17, 18}) {
    for (bool direct : {false, true}) {
      IntegratorSettings set;
      set.dt = 1e-3;
      set.t_final = 0.1;
      Rk4Stepper stepper(set);
      StateVec x(n);
      for (int i = 0; i < n; ++i) x[i] = u(g);
      stepper.initialise(sys, 0.0, x);
      StateVec f(n), y = x, next(n);
      Rk4Workspace<StateVec> w(n);
      for (long k = 0; !stepper.finished(); ++k) {
        sys.derivative(stepper.t(), stepper.x(), f);
        const double t1 = direct ? stepper.step_on(sys, f).t1 : stepper.step(f).t1;
        detail::rk4_step_dynamic(test_rhs, k * set.dt, set.dt, (k + 1) * set.dt, y, f, w, next);
        y = next;
        ASSERT_TRUE(same_bits(t1, (k + 1) * set.dt)) << "n=" << n << " step " << k;
        for (int i = 0; i < n; ++i)
          ASSERT_TRUE(same_bits(stepper.x()[i], y[i])) << "n=" << n << " step " << k << " entry " << i;
      }
    }
  }
}

TEST(HotPathDisturbance, TermByTermFallbackBeyondTheFlatArraysEqualsTheChannelSums) {
  std::array<SinusoidChannel, 3> ch;
  for (int k = 0; k < 20; ++k) ch[k % 3].terms.push_back({1.0 + k, 0.05 * (k + 1), 0.1 * k, k % 2 == 0});
  ch[1].bias = -2.0;
  ch[2].scale = 1e3;
  const SinusoidsDisturbance d(ch);  // 20 distinct angles: more than the flat arrays hold
  for (int i = 0; i <= 1000; ++i) {
    const double t = i * 0.137;
    const Vec3 v = d.eval(t);
    for (int c = 0; c < 3; ++c) EXPECT_TRUE(same_bits(v[c], ch[c].eval(t))) << "t=" << t << " channel " << c;
  }
}

TEST(HotPathStateChecks, VectorisedChecksEqualTheScalarPredicates) {
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  const double big = std::numeric_limits<double>::max();
  const double lim = 1e6;
  for (int n = 0; n <= 21; ++n) {
    for (int pos = 0; pos < std::max(n, 1); ++pos) {
      for (double bad : {0.5, -0.5, lim, -lim, std::nextafter(lim, inf), -std::nextafter(lim, inf), 1e300, -big,
                         inf, -inf, nan, -nan}) {
        StateVec x = StateVec::Constant(n, 0.25);
        if (n > 0) x[pos] = bad;
        bool within = true, finite = true;
        for (int i = 0; i < n; ++i) {
          within &= std::fabs(x[i]) <= lim;
          finite &= std::isfinite(x[i]);
        }
        EXPECT_EQ(all_within(x, lim), within) << "n=" << n << " pos=" << pos << " value " << bad;
        EXPECT_EQ(all_finite(x), finite) << "n=" << n << " pos=" << pos << " value " << bad;
        EXPECT_EQ(all_finite(x), x.allFinite()) << "n=" << n << " pos=" << pos << " value " << bad;
        EXPECT_EQ(all_within(x, big), x.allFinite()) << "n=" << n << " pos=" << pos << " value " << bad;
      }
    }
  }
}

TEST(HotPathPower, SigPairFiveThirdsEqualsTheDispatchedSigPairBitForBit) {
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

// The paired cube root (third round, binn_ntsm's two surfaces in one SSE2
// pass) is the same operations lane by lane: bit for bit cbrt_positive of each,
// for every pairing of fast-range and fallback inputs (0, subnormal, inf, NaN, negative).
TEST(HotPathPower, PairedCbrtAndSigPairsEqualTheSingleOnesBitForBit) {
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
    double rx, ry;
    cbrt_positive_pair(std::fabs(x), std::fabs(y), rx, ry);
    ASSERT_TRUE(same(rx, cbrt_positive(std::fabs(x))) && same(ry, cbrt_positive(std::fabs(y)))) << x << " " << y;
    SigPair px, py;
    sig_pair_5_3_two(x, y, px, py);
    const SigPair qx = sig_pair_5_3(x), qy = sig_pair_5_3(y);
    ASSERT_TRUE(same(px.first, qx.first) && same(px.second, qx.second)) << x;
    ASSERT_TRUE(same(py.first, qy.first) && same(py.second, qy.second)) << y;
  }
}

}  // namespace
}  // namespace usv
