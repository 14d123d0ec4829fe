// Pieces shared by the extended state observers "neso" (eq. 16-19) and "leso"
// (docs/mathematics.md section 7): both estimate z1^ = eta, z2^ = eta', z3^ = d in the earth
// frame, eta'' = F1 + F2 tau + d, F2 = J M^-1, d = J M^-1 tau_d, and differ only
// in the correction terms (fal vs. identity). Header-only and allocation-free:
// the functions sit in evaluate() / add_input(), the hot path.
//
// Observer state layout: xo[0..2] = z1^, xo[3..5] = z2^, xo[6..8] = z3^.
#pragma once

#include <cmath>

#include "core/math.hpp"
#include "core/types.hpp"
#include "plants/vessel.hpp"

namespace usv::eso {

constexpr int kStateSize = 9;

// The nominal model as the ESOs read it: M, D and M^-1 as reciprocals formed
// once (the evaluations multiply instead of divide, within an ulp of the
// quotients).
struct Model {
  double m11, m22, m33, d11, d22, d33;
  double im11, im22, im33;  // 1/m11, 1/m22, 1/m33
  explicit Model(const VesselParams& p)
      : m11(p.m11), m22(p.m22), m33(p.m33), d11(p.d11), d22(p.d22), d33(p.d33), im11(1.0 / p.m11),
        im22(1.0 / p.m22), im33(1.0 / p.m33) {}
};

// z1^(0) = eta(0), z2^(0) = J(psi0) nu(0) (or 0 with `zero_velocity`), z3^(0) = 0
// (docs/mathematics.md section 4; the paper is silent).
inline void init_state(const VesselState& x0, bool zero_velocity, double* xo) {
  const CosSin cs = x0.heading();
  const double c = cs.c, s = cs.s;
  for (int i = 0; i < 3; ++i) xo[i] = x0.eta[i];
  xo[3] = zero_velocity ? 0.0 : c * x0.nu[0] - s * x0.nu[1];
  xo[4] = zero_velocity ? 0.0 : s * x0.nu[0] + c * x0.nu[1];
  xo[5] = zero_velocity ? 0.0 : x0.nu[2];
  for (int i = 6; i < 9; ++i) xo[i] = 0.0;
}

// F1^ = J' nu^ + J M^-1 (-C(nu) nu^ - D nu^), nu^ = J^T z2^, J' = r S J (eq. 16-17).
// C uses the measured nu (full-state feedback), the velocity terms use nu^.
// c, s = cos psi, sin psi of the measured heading. J' nu^ = r S J J^T z2^ =
// r S z2^ = r (-z2y^, z2x^, 0), formed so rather than through nu^ (the same
// up to the rounding of c^2 + s^2 = 1, and fewer operations).
inline void f1_hat(const Model& m, const VesselState& x, double c, double s, const double* xo,
                   double F1[3]) {
  const double u = x.nu[0], v = x.nu[1], r = x.nu[2];
  const double m11 = m.m11, m22 = m.m22;
  const double z2x = xo[3], z2y = xo[4], z2r = xo[5];
  const double uh = c * z2x + s * z2y, vh = -s * z2x + c * z2y, rh = z2r;
  const double b0 = (m22 * v * rh - m.d11 * uh) * m.im11;
  const double b1 = (-m11 * u * rh - m.d22 * vh) * m.im22;
  const double b2 = (-m22 * v * uh + m11 * u * vh - m.d33 * rh) * m.im33;
  F1[0] = -r * z2y + (c * b0 - s * b1);
  F1[1] = r * z2x + (s * b0 + c * b1);
  F1[2] = b2;
}

// tau_d^ and tau_d^' from z3^ and z3^' (docs/mathematics.md section 4):
//  corrected: tau_d^ = M J^T z3^ (inverts d = J M^-1 tau_d), tau_d^' = M (J'^T z3^ + J^T z3^'),
//             J'^T = -r J^T S;
//  paper:     tau_d^ = J^T M z3^ (the paper's J^-1 M d^), differentiated likewise.
inline void tau_d_hat(const Model& m, double r, double c, double s, const double* xo,
                      const double z3_dot[3], bool paper_form, DisturbanceEstimate& est) {
  const double m11 = m.m11, m22 = m.m22, m33 = m.m33;
  const double z3x = xo[6], z3y = xo[7], z3r = xo[8];
  const double jt0 = c * z3x + s * z3y, jt1 = -s * z3x + c * z3y;
  const double jt0_dot = r * (-s * z3x + c * z3y) + c * z3_dot[0] + s * z3_dot[1];
  const double jt1_dot = r * (-c * z3x - s * z3y) - s * z3_dot[0] + c * z3_dot[1];
  if (!paper_form) {
    est.tau_d_hat = {m11 * jt0, m22 * jt1, m33 * z3r};
    est.tau_d_hat_dot = {m11 * jt0_dot, m22 * jt1_dot, m33 * z3_dot[2]};
  } else {
    const double mx = m11 * z3x, my = m22 * z3y;
    const double mx_dot = m11 * z3_dot[0], my_dot = m22 * z3_dot[1];
    est.tau_d_hat = {c * mx + s * my, -s * mx + c * my, m33 * z3r};
    est.tau_d_hat_dot = {r * (-s * mx + c * my) + c * mx_dot + s * my_dot,
                         r * (-c * mx - s * my) - s * mx_dot + c * my_dot, m33 * z3_dot[2]};
  }
}

// The input term of z2^': F2 tau = J M^-1 tau.
inline void add_input(const Model& m, const VesselState& x, const Vec3& tau, double* xo_dot) {
  const CosSin cs = x.heading();
  const double c = cs.c, s = cs.s;
  const double a0 = tau[0] * m.im11, a1 = tau[1] * m.im22;
  xo_dot[3] += c * a0 - s * a1;
  xo_dot[4] += s * a0 + c * a1;
  xo_dot[5] += tau[2] * m.im33;
}

// eta^ = z1^, nu^ = J^T z2^.
inline void state_estimate(const VesselState& x, const double* xo, Vec3& eta_hat, Vec3& nu_hat) {
  const CosSin cs = x.heading();
  const double c = cs.c, s = cs.s;
  eta_hat = {xo[0], xo[1], xo[2]};
  nu_hat = {c * xo[3] + s * xo[4], -s * xo[3] + c * xo[4], xo[5]};
}

}  // namespace usv::eso
