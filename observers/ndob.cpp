// Equations: see observers/ndob.hpp (docs/mathematics.md section 7).
#include "observers/ndob.hpp"

namespace usv {

void NdobParams::validate(const std::string& path) const { require_positive(path, "K", K); }

Ndob::Ndob(const NdobParams& p, const VesselParams& nominal) : p_(p), v_(nominal) {
  mass_diag_ = {nominal.m11, nominal.m22, nominal.m33};
  for (int i = 0; i < 3; ++i) km_[i] = p_.K[i] * mass_diag_[i];
}

void Ndob::init_state(const VesselState& x0, double* xo) const {
  for (int i = 0; i < 3; ++i) xo[i] = -km_[i] * x0.nu[i];  // tau_d^(0) = 0
}

void Ndob::evaluate(double, const VesselState& x, const double* xo, DisturbanceEstimate& est,
                    double* xo_dot) const {
  const double u = x.nu[0], v = x.nu[1], r = x.nu[2];
  // f(nu) = -C(nu) nu - D nu (eq. 3 times M, without tau and tau_d).
  const double f[3] = {v_.m22 * v * r - v_.d11 * u, -v_.m11 * u * r - v_.d22 * v,
                       (v_.m11 - v_.m22) * u * v - v_.d33 * r};
  for (int i = 0; i < 3; ++i) {
    const double km_nu = km_[i] * x.nu[i];
    xo_dot[i] = -p_.K[i] * xo[i] - p_.K[i] * (f[i] + km_nu);  // the -K tau part is added in add_input
    est.tau_d_hat[i] = xo[i] + km_nu;
  }
  est.tau_d_hat_dot.setZero();  // K (tau_d - tau_d^) needs the unknown tau_d (see header)
}

void Ndob::add_input(const VesselState&, const Vec3& tau, const double*, double* xo_dot) const {
  for (int i = 0; i < 3; ++i) xo_dot[i] -= p_.K[i] * tau[i];
}

json Ndob::to_json() const {
  json j = write_params(p_);
  j["type"] = "ndob";
  return j;
}

}  // namespace usv
