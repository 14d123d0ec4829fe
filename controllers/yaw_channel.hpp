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

#include "controllers/virtual_control.hpp"
#include "plants/vessel.hpp"

namespace usv {

struct YawChannel {
  double v_dot = 0, u_dot = 0;  // model v', u' (eq. 3) with tau_d^
  double ve_dot = 0;            // ve' = v' - alpha_v' (exact alpha_v')
  double b_raw = 0;             // m22 alpha_u - m11 u
  double b = 0;                 // after the |b| >= b_min guard (guard_b)
  bool guarded = false;         // the guard changed b
};

// The guard on b of eq. 43: |b| >= b_min, keeping b's sign (b = 0 counts as
// positive). Sets `guarded` when it changes b.
double guard_b(double b, double b_min, bool& guarded);

YawChannel yaw_channel(const VesselParams& model, const VesselState& x, const VirtualLaw& w,
                       const DisturbanceEstimate& dh, double tau_u, double b_min);

// h of eq. 42 with the controller's alpha_u' and omega'. `bracket` is added
// inside m22 m33 (r alpha_u' - omega' + bracket): binn_ntsm's reaching term
// c2 sig^(2 - p2/q2)(ve'), where eq. 42 places it; smc and nftsm pass 0 and add
// their own terms to h.
double yaw_h(const YawChannel& y, const VesselParams& model, const VesselState& x, const VirtualLaw& w,
             const DisturbanceEstimate& dh, double alpha_u_dot, double omega_dot, double bracket = 0.0);

}  // namespace usv
