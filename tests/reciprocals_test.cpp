#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "controllers/yaw_channel.hpp"
#include "core/types.hpp"
#include "float_bits.hpp"
#include "observers/eso_common.hpp"
#include "plants/vessel.hpp"

namespace usv {
namespace {

using test::same_bits;
using test::sweep_inputs;
using test::ulp_distance;

// Inexact: M^-1 as reciprocals formed once (the plant's nu',
// the ESOs' F1^ and input term, binn_ntsm's model v' and u'), and the ESOs'
// J' nu^ as r S z2^ (J J^T = I). Ground: eq. 3 / eq. 16-17 in long double in
// the printed form (divisions, J' nu^ through nu^ = J^T z2^). Bound: each
// result is a sum of at most ~8 products, each rounded a few times (the
// reciprocal once more, and the rotations' c^2 + s^2 = 1 within ~4 u), so
// |error| <= 16 u S / m with S the sum of the magnitudes of the numerator's
// terms (times |c|, |s| <= 1 where rotated).
TEST(Reciprocals, PlantObserverAndYawModelsAreEq3AndEq16WithinRounding) {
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
    const CosSin cs = x.heading();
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

}  // namespace
}  // namespace usv
