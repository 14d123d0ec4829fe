// Equations: see controllers/yaw_channel.hpp (eq. 40-42).
#include "controllers/yaw_channel.hpp"

#include <cmath>

namespace usv {

double guard_b(double b, double b_min, bool& guarded) {
  guarded = std::fabs(b) < b_min;
  if (guarded) return b < 0 ? -b_min : b_min;
  return b;
}

YawChannel yaw_channel(const VesselParams& model, const VesselState& x, const VirtualLaw& w,
                       const DisturbanceEstimate& dh, double tau_u, double b_min) {
  const double m11 = model.m11, m22 = model.m22;
  const double d11 = model.d11, d22 = model.d22;
  const double u = x.nu[0], v = x.nu[1], r = x.nu[2];
  YawChannel y;
  y.v_dot = (-m11 * u * r - d22 * v + dh.tau_d_hat[1]) / m22;             // eq. 3
  y.u_dot = (m22 * v * r - d11 * u + tau_u + dh.tau_d_hat[0]) / m11;      // eq. 3
  y.ve_dot = y.v_dot - w.alpha_v_dot;
  y.b_raw = m22 * w.alpha_u - m11 * u;
  y.b = guard_b(y.b_raw, b_min, y.guarded);
  return y;
}

double yaw_h(const YawChannel& y, const VesselParams& model, const VesselState& x, const VirtualLaw& w,
             const DisturbanceEstimate& dh, double alpha_u_dot, double omega_dot, double bracket) {
  const double m11 = model.m11, m22 = model.m22, m33 = model.m33;
  const double d22 = model.d22, d33 = model.d33;
  const double u = x.nu[0], v = x.nu[1], r = x.nu[2];
  // One expression, in the operation order of eq. 42 (results stay bit-identical).
  return m22 * w.alpha_u * ((m11 - m22) * u * v - d33 * r) +
         m22 * m33 * (r * alpha_u_dot - omega_dot + bracket) - d22 * m33 * y.v_dot - m11 * m33 * y.u_dot * r +
         m11 * d33 * u * r + m11 * (m22 - m11) * u * u * v + m33 * dh.tau_d_hat_dot[1];
}

}  // namespace usv
