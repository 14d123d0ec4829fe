// 3-DOF underactuated surface vessel, eq. 1-3, with the BAY CLASS patrol vessel
// of Table 1 as default (SPEC section 1).
#pragma once

#include <cmath>
#include <optional>
#include <string>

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

  template <class Self, class V>
  static void visit(Self& self, V& v) {
    v("m11", self.m11); v("m22", self.m22); v("m33", self.m33);
    v("d11", self.d11); v("d22", self.d22); v("d33", self.d33);
    v("tau_u_max", self.tau_u_max); v("tau_r_max", self.tau_r_max);
  }
  void validate(const std::string& path) const;
};

// J(psi), the planar rotation of eq. 1.
inline Mat3 rotation(double psi) {
  const double c = std::cos(psi), s = std::sin(psi);
  Mat3 J;
  J << c, -s, 0, s, c, 0, 0, 0, 1;
  return J;
}

// The vessel, immutable: one instance serves every thread.
class Vessel {
 public:
  explicit Vessel(const VesselParams& p) : p_(p) {}
  const VesselParams& params() const { return p_; }

  // The plant clips the commanded input to the actuator limits (SPEC section 1).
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
    const double psi = s.eta[2];
    const double u = s.nu[0], v = s.nu[1], r = s.nu[2];
    const double c = std::cos(psi), sn = std::sin(psi);
    eta_dot[0] = u * c - v * sn;
    eta_dot[1] = u * sn + v * c;
    eta_dot[2] = r;
    nu_dot[0] = (p_.m22 * v * r - p_.d11 * u + tau[0] + tau_d[0]) / p_.m11;
    nu_dot[1] = (-p_.m11 * u * r - p_.d22 * v + tau_d[1]) / p_.m22;
    nu_dot[2] = ((p_.m11 - p_.m22) * u * v - p_.d33 * r + tau[2] + tau_d[2]) / p_.m33;
  }

  double kinetic_energy(const Vec3& nu) const {
    return 0.5 * (p_.m11 * nu[0] * nu[0] + p_.m22 * nu[1] * nu[1] + p_.m33 * nu[2] * nu[2]);
  }

 private:
  VesselParams p_;
};

}  // namespace usv
