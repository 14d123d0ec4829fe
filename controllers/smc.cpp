// Equations: see controllers/smc.hpp (docs/mathematics.md section 6, derivation beside the class).
#include "controllers/smc.hpp"

#include <cmath>

#include "controllers/yaw_channel.hpp"
#include "core/math.hpp"

namespace usv {

void SmcParams::validate(const std::string& path) const {
  guidance.validate(path);
  require_positive(path, "c1", c1);
  require_positive(path, "c2", c2);
  require_positive(path, "k1s", k1s);
  require_positive(path, "k2s", k2s);
  require_one_of(path, "switching", switching, {"sign", "sat"});
  require_positive(path, "sat_delta", sat_delta);
  require_normal_positive(path, "b_min", b_min);  // 1 / b is formed (yaw_channel)
}

Smc::Smc(const SmcParams& p, const ControllerContext& ctx)
    : VirtualLawController(p, ctx), use_sat_(p.switching == "sat") {}

double Smc::switching(double s) const { return use_sat_ ? sat(s, p_.sat_delta) : sign(s); }

Vec3 Smc::compute(double, const VesselState& x, const RefPoint& ref, const DisturbanceEstimate& dh,
                  const double* xc, double* xc_dot, ControlDiagnostics& diag) const {
  const double m11 = model_.m11, m22 = model_.m22, m33 = model_.m33;
  const double u = x.nu[0], v = x.nu[1], r = x.nu[2];

  const VirtualLaw w = virtual_law(law_, x, ref);  // eq. 8-11, 38 (exact alpha_u', alpha_v')
  const double ue = u - w.alpha_u;
  const double ve = v - w.alpha_v;
  xc_dot[0] = ue;

  // Surge: s1 = ue + c1 ∫ue, m11 s1' = -k1s sw(s1) (ideal observer).
  const double s1 = ue + p_.c1 * xc[0];
  const double tau_u = -m22 * v * r + model_.d11 * u + m11 * (w.alpha_u_dot - p_.c1 * ue) - p_.k1s * switching(s1) -
                       dh.tau_d_hat[0];

  // Yaw: s2 = ve' + c2 ve, m22 m33 s2' = -b k2s sw(s2) (ideal observer).
  const YawChannel y = yaw_channel(model_, yaw_k_, x, w, dh, tau_u, p_.b_min);
  const double h0 = yaw_h(y, model_, yaw_k_, x, w, dh, w.alpha_u_dot, omega_rate(law_, x, ref, w, y.u_dot, y.v_dot));
  const double s2 = y.ve_dot + p_.c2 * ve;
  const double tau_r = -(h0 + m22 * m33 * p_.c2 * y.ve_dot) * y.inv_b - p_.k2s * switching(s2) - dh.tau_d_hat[2];

  fill_diagnostics(diag, w, ue, ve, s1, s2, y.guarded);
  diag[kVirtualLawChannels] = y.b_raw;
  return {tau_u, 0.0, tau_r};
}

json Smc::to_json() const {
  json j = write_params(p_);
  j["type"] = "smc";
  return j;
}

}  // namespace usv
