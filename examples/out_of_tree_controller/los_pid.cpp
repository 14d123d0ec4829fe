#include "los_pid.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <memory>
#include <utility>

namespace los_pid {

void Params::validate(const std::string& path) const {
  usv::require_positive(path, "lookahead", lookahead);
  usv::require_nonnegative(path, "k_s", k_s);
  usv::require_positive(path, "u_max", u_max);
  const std::initializer_list<std::pair<const char*, double>> gains = {
      {"kp_u", kp_u}, {"ki_u", ki_u}, {"kp_psi", kp_psi}, {"kd_psi", kd_psi}, {"ki_psi", ki_psi}};
  for (const auto& [key, v] : gains) usv::require_nonnegative(path, key, v);
}

usv::Vec3 LosPid::compute(double, const usv::VesselState& x, const usv::RefPoint& ref, const usv::DisturbanceEstimate&,
                          const double* xc, double* xc_dot, usv::ControlDiagnostics& diag) const {
  const double pi = 3.14159265358979323846;
  const double speed = std::hypot(ref.xd1, ref.yd1);
  // At rest the reference has no direction: steer towards the point instead.
  const double chi_p = speed > 1e-9 ? std::atan2(ref.yd1, ref.xd1) : std::atan2(ref.yd - x.eta[1], ref.xd - x.eta[0]);
  const double c = std::cos(chi_p), s = std::sin(chi_p);
  const double along = c * (ref.xd - x.eta[0]) + s * (ref.yd - x.eta[1]);
  const double cross = -s * (x.eta[0] - ref.xd) + c * (x.eta[1] - ref.yd);
  const double psi_d = chi_p - std::atan(cross / p_.lookahead);
  const double e_psi = std::remainder(psi_d - x.eta[2], 2 * pi);
  const double u_d = std::clamp(speed + p_.k_s * along, 0.0, p_.u_max);
  const double e_u = u_d - x.nu[0];
  xc_dot[0] = e_u;
  xc_dot[1] = e_psi;
  const double tau_u = m_.d11 * u_d + m_.m11 * (p_.kp_u * e_u + p_.ki_u * xc[0]);
  const double tau_r = m_.d33 * x.nu[2] + m_.m33 * (p_.kp_psi * e_psi + p_.ki_psi * xc[1] - p_.kd_psi * x.nu[2]);
  diag[0] = u_d;  // in the order of diagnostic_channels()
  diag[1] = e_u;
  diag[2] = cross;
  diag[3] = psi_d;
  diag[4] = e_psi;
  return usv::Vec3(tau_u, 0.0, tau_r);
}

usv::json LosPid::to_json() const {
  usv::json j = usv::write_params(p_);
  j["type"] = kName;
  return j;
}

std::unique_ptr<usv::Controller> make(const usv::json& section, const std::string& path,
                                      const usv::ControllerContext& ctx) {
  return std::make_unique<LosPid>(usv::read_params<Params>(section, path), ctx);
}

}  // namespace los_pid
