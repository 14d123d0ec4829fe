// The yaw-channel algebra shared by every controller on the virtual law
// (binn_ntsm, ntsm, smc, nftsm): differentiating ve' = v' - alpha_v' along the
// plant (eq. 3) gives (eq. 40-42)
//   m22 m33 ve'' = b (tau_r + tau_dr) + h,   b = m22 alpha_u - m11 u,
//   h = m22 alpha_u ((m11 - m22) u v - d33 r) + m22 m33 (r alpha_u' - omega')
//       - d22 m33 v' - m11 m33 u' r + m11 d33 u r + m11 (m22 - m11) u^2 v + m33 tau_dv^'
// (eq. 42 without its reaching term). Derivation:
//   m22 m33 v'' = -m11 m33 u' r - m11 u (tau_r + tau_dr) - d22 m33 v' + m33 tau_dv'
//                 + m11 d33 u r + m11 (m22 - m11) u^2 v                      (eq. 40)
//   m22 m33 alpha_v'' = m22 m33 (-r' alpha_u - r alpha_u' + omega'),
//   m33 r' = (m11 - m22) u v - d33 r + tau_r + tau_dr                        (eq. 3)
// v' and u' use the nominal model with the estimated disturbance and the surge
// input just computed (u' does not depend on tau_r: no algebraic loop). Each
// controller passes the alpha_u' and omega' it actually uses: exact (smc,
// nftsm, ntsm) or the BINN / command-filter substitutes (binn_ntsm, eq. 30, 39).
#pragma once

#include <cmath>

#include "controllers/virtual_control.hpp"
#include "plants/vessel.hpp"

namespace usv {

struct YawChannel {
  double v_dot = 0, u_dot = 0;  // model v', u' (eq. 3) with tau_d^
  double ve_dot = 0;            // ve' = v' - alpha_v' (exact alpha_v')
  double b_raw = 0;             // m22 alpha_u - m11 u
  double b = 0;                 // after the |b| >= b_min guard (guard_b)
  double inv_b = 0;             // 1 / b: formed as soon as b is known, tau_r multiplies by it
  bool guarded = false;         // the guard changed b
};

// The guard on b of eq. 43: |b| >= b_min, keeping b's sign (b = 0 counts as
// positive). Sets `guarded` when it changes b.
inline double guard_b(double b, double b_min, bool& guarded) {
  guarded = std::fabs(b) < b_min;
  if (guarded) return b < 0 ? -b_min : b_min;
  return b;
}

// The model products of eq. 42, formed once at construction (the same
// products yaw_h formed per call: its results are bit for bit unchanged).
struct YawConstants {
  double m11_minus_m22 = 0, m22_m33 = 0, d22_m33 = 0, m11_m33 = 0, m11_d33 = 0, m11_m22_minus_m11 = 0;
  double inv_m11 = 0, inv_m22 = 0;  // the reciprocals of the model v', u' (yaw_channel with constants)
  YawConstants() = default;
  explicit YawConstants(const VesselParams& m)
      : m11_minus_m22(m.m11 - m.m22), m22_m33(m.m22 * m.m33), d22_m33(m.d22 * m.m33), m11_m33(m.m11 * m.m33),
        m11_d33(m.m11 * m.d33), m11_m22_minus_m11(m.m11 * (m.m22 - m.m11)), inv_m11(1.0 / m.m11),
        inv_m22(1.0 / m.m22) {}
};

// Header-inline (as virtual_law is): every controller calls these once per RK
// stage, and inlined into compute() their inputs stay in registers instead of
// passing through a YawChannel in memory. v' and u' (eq. 3) multiply by the
// reciprocals of m22, m11 held in YawConstants instead of dividing (every
// controller: within an ulp of the quotients, tests/reciprocals_test.cpp).
// The model v' of yaw_channel: it does not depend on tau_u, so a controller may
// form it (and ve') before its surge law.
inline double yaw_v_dot(const VesselParams& model, const YawConstants& k, const VesselState& x,
                        const DisturbanceEstimate& dh) {
  return (-model.m11 * x.nu[0] * x.nu[2] - model.d22 * x.nu[1] + dh.tau_d_hat[1]) * k.inv_m22;
}
inline YawChannel yaw_channel(const VesselParams& model, const YawConstants& k, const VesselState& x,
                              const VirtualLaw& w, const DisturbanceEstimate& dh, double tau_u, double b_min) {
  const double m11 = model.m11, m22 = model.m22;
  const double d11 = model.d11;
  const double u = x.nu[0], v = x.nu[1], r = x.nu[2];
  YawChannel y;
  y.v_dot = yaw_v_dot(model, k, x, dh);                                    // eq. 3
  y.u_dot = (m22 * v * r - d11 * u + dh.tau_d_hat[0] + tau_u) * k.inv_m11;  // eq. 3, tau_u (the latest) last
  y.ve_dot = y.v_dot - w.alpha_v_dot;
  y.b_raw = m22 * w.alpha_u - m11 * u;
  y.b = guard_b(y.b_raw, b_min, y.guarded);
  // b depends only on the state and alpha_u, h on the surge law's output: the
  // division runs beside the surge law instead of after h, on the critical
  // path (within an ulp of h / b).
  y.inv_b = 1.0 / y.b;
  return y;
}

// h of eq. 42 with the controller's alpha_u' and omega'. `bracket` is added
// inside m22 m33 (r alpha_u' - omega' + bracket): binn_ntsm's reaching term
// c2 sig^(2 - p2/q2)(ve'), where eq. 42 places it; smc and nftsm pass 0 and add
// their own terms to h.
inline double yaw_h(const YawChannel& y, const VesselParams& model, const YawConstants& k, const VesselState& x,
                    const VirtualLaw& w, const DisturbanceEstimate& dh, double alpha_u_dot, double omega_dot,
                    double bracket = 0.0) {
  const double m22 = model.m22, m33 = model.m33;
  const double d33 = model.d33;
  const double u = x.nu[0], v = x.nu[1], r = x.nu[2];
  // The terms of eq. 42 with the u' term last: u'
  // depends on tau_u, the latest operand, and three additions after it lay
  // on the critical path of tau_r (within rounding of eq. 42's order).
  return m22 * w.alpha_u * (k.m11_minus_m22 * u * v - d33 * r) + k.m22_m33 * (r * alpha_u_dot - omega_dot + bracket) -
         k.d22_m33 * y.v_dot + k.m11_d33 * u * r + k.m11_m22_minus_m11 * u * u * v + m33 * dh.tau_d_hat_dot[1] -
         k.m11_m33 * y.u_dot * r;
}

}  // namespace usv
