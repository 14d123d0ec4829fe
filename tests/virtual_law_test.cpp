#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "controllers/virtual_control.hpp"
#include "float_bits.hpp"

namespace usv {
namespace {

using test::same_bits;
using test::sweep_inputs;
using test::ulp_distance;

// virtual_law factors the corrected eq. 38 as ax' = xd'' - (k1/L)(xe' - xe P),
// P = (xe xe' + ye ye')/L^2 (likewise ay'). Ground: the unfactored
// eq38_brackets in long double on virtual_law's own xe, ye, xe', ye'. Bound:
// each of the ~8 roundings on the path of a term is relative (u = 2^-53) to
// that term, so |error| <= 16 u S with S the sum of the magnitudes of the
// terms, S = |xd''| + (k1/L)(|xe'| + |xe| (|xe xe'| + |ye ye'|)/L^2) (y likewise);
// ax, ay = xd' - (k/L) xe within 4 u (|xd'| + |k xe / L|).
TEST(VirtualLaw, FactoredEq38IsTheBracketsWithinRounding) {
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

}  // namespace
}  // namespace usv
