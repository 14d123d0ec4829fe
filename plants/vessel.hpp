// 3-DOF underactuated surface vessel, eq. 1-3, with the BAY CLASS patrol vessel
// of Table 1 as default (docs/mathematics.md section 1).
#pragma once

#include <cmath>
#include <optional>
#include <string>

#include "core/math.hpp"
#include "core/params.hpp"
#include "core/types.hpp"

namespace usv {

struct VesselParams {
  // Table 1 of the paper (other sources quote m22 = 2.179e5, d22 = 1.17e5).
  double m11 = 1.2e5;   // kg
  double m22 = 1.779e5; // kg
  double m33 = 6.36e7;  // kg m^2
  double d11 = 2.15e4;  // kg/s
  double d22 = 1.47e5;  // kg/s
  double d33 = 8.02e6;  // kg m^2/s
  // Actuator magnitude limits, applied by the plant; null = unlimited (the paper).
  std::optional<double> tau_u_max;  // N
  std::optional<double> tau_r_max;  // N m
  // Actuator dynamics (plants/actuator.hpp), each 0 = off: rate limits of the
  // applied surge force and yaw moment, and the time constant of the lag.
  double tau_u_rate_max = 0;          // N/s
  double tau_r_rate_max = 0;          // N m/s
  double actuator_time_constant = 0;  // s

  template <class Self, class V>
  static void visit(Self& self, V& v) {
    v("m11", self.m11); v("m22", self.m22); v("m33", self.m33);
    v("d11", self.d11); v("d22", self.d22); v("d33", self.d33);
    v("tau_u_max", self.tau_u_max); v("tau_r_max", self.tau_r_max);
    v("tau_u_rate_max", self.tau_u_rate_max); v("tau_r_rate_max", self.tau_r_rate_max);
    v("actuator_time_constant", self.actuator_time_constant);
  }
  // Whether the applied input is a state of the plant (a rate limit or a lag is on).
  bool actuator_dynamics() const { return tau_u_rate_max > 0 || tau_r_rate_max > 0 || actuator_time_constant > 0; }
  void validate(const std::string& path) const;
};

// The lumped disturbance an observer built on the `nominal` model can estimate when
// the vessel is really `plant` (docs/mathematics.md section 9.2): the body-frame
// force that makes the nominal model reproduce the plant's true acceleration nu',
//   tau_lumped = M_n nu' + C_n(nu) nu + D_n nu - tau
//              = tau_d + (M_n - M_p) nu' + (C_n(nu) - C_p(nu)) nu + (D_n - D_p) nu
// (the second line by eq. 2 of the plant, M_p nu' = -C_p nu - D_p nu + tau + tau_d),
// with C(nu) nu = [-m22 v r, m11 u r, (m22 - m11) u v]. Written as tau_d plus the
// model-error terms, so that without model error it is tau_d bit for bit.
inline Vec3 lumped_disturbance(const VesselParams& nominal, const VesselParams& plant, const Vec3& nu,
                               const Vec3& nu_dot, const Vec3& tau_d) {
  const double dm11 = nominal.m11 - plant.m11, dm22 = nominal.m22 - plant.m22, dm33 = nominal.m33 - plant.m33;
  const double dd11 = nominal.d11 - plant.d11, dd22 = nominal.d22 - plant.d22, dd33 = nominal.d33 - plant.d33;
  const double u = nu[0], v = nu[1], r = nu[2];
  Vec3 out;
  out[0] = tau_d[0] + (dm11 * nu_dot[0] - dm22 * v * r + dd11 * u);
  out[1] = tau_d[1] + (dm22 * nu_dot[1] + dm11 * u * r + dd22 * v);
  out[2] = tau_d[2] + (dm33 * nu_dot[2] + (dm22 - dm11) * u * v + dd33 * r);
  return out;
}

// The vessel, immutable: one instance serves every thread.
class Vessel {
 public:
  explicit Vessel(const VesselParams& p) : p_(p), inv_m11_(1.0 / p.m11), inv_m22_(1.0 / p.m22), inv_m33_(1.0 / p.m33) {}
  const VesselParams& params() const { return p_; }

  // The plant clips the commanded input to the actuator limits (docs/mathematics.md section 1).
  Vec3 apply_limits(const Vec3& tau_cmd) const {
    Vec3 tau = tau_cmd;
    tau[1] = 0.0;  // no sway actuator
    if (p_.tau_u_max) tau[0] = std::clamp(tau[0], -*p_.tau_u_max, *p_.tau_u_max);
    if (p_.tau_r_max) tau[2] = std::clamp(tau[2], -*p_.tau_r_max, *p_.tau_r_max);
    return tau;
  }
  bool saturated(const Vec3& tau_cmd) const {
    return (p_.tau_u_max && std::fabs(tau_cmd[0]) > *p_.tau_u_max) ||
           (p_.tau_r_max && std::fabs(tau_cmd[2]) > *p_.tau_r_max);
  }

  // eq. 3: eta' and nu' for the applied input tau and the disturbance tau_d.
  void derivative(const VesselState& s, const Vec3& tau, const Vec3& tau_d, Vec3& eta_dot,
                  Vec3& nu_dot) const {
    const double u = s.nu[0], v = s.nu[1], r = s.nu[2];
    const CosSin cs = s.heading();  // formed once per stage, shared with the controller and observer
    const double c = cs.c, sn = cs.s;
    eta_dot[0] = u * c - v * sn;
    eta_dot[1] = u * sn + v * c;
    eta_dot[2] = r;
    // M^-1 as the reciprocals formed at construction (a multiplication
    // instead of a division, within an ulp of the quotient). The input is
    // added last: in the closed loop it is the latest operand, the end of the
    // stage's dependency chain.
    nu_dot[0] = (p_.m22 * v * r - p_.d11 * u + tau_d[0] + tau[0]) * inv_m11_;
    nu_dot[1] = (-p_.m11 * u * r - p_.d22 * v + tau_d[1]) * inv_m22_;
    nu_dot[2] = ((p_.m11 - p_.m22) * u * v - p_.d33 * r + tau_d[2] + tau[2]) * inv_m33_;
  }

  double kinetic_energy(const Vec3& nu) const {
    return 0.5 * (p_.m11 * nu[0] * nu[0] + p_.m22 * nu[1] * nu[1] + p_.m33 * nu[2] * nu[2]);
  }

 private:
  VesselParams p_;
  double inv_m11_, inv_m22_, inv_m33_;  // 1/m11, 1/m22, 1/m33 of p_
};

}  // namespace usv
