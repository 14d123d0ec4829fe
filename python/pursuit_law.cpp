#include "python/pursuit_law.hpp"

#include <cmath>

namespace usv::python {

Vec3 PursuitLaw::compute(double, const VesselState& x, const RefPoint& ref, const DisturbanceEstimate& d_hat,
                         const double* xc, double* xc_dot, ControlDiagnostics& diag) const {
  const double px = x.eta[0], py = x.eta[1], psi = x.eta[2];
  const double u = x.nu[0], v = x.nu[1], r = x.nu[2];
  const double ex = ref.xd - px, ey = ref.yd - py;
  const double wx = ref.xd1 + g_.kp * ex, wy = ref.yd1 + g_.kp * ey;
  const double ud = std::sqrt(wx * wx + wy * wy);
  const double psid = std::atan2(wy, wx);
  double e = psid - psi;
  e = std::atan2(std::sin(e), std::cos(e));
  const double eu = ud - u;
  const double tau_u = g_.m11 * (g_.ku * eu + g_.ki * xc[0]) - g_.m22 * v * r + g_.d11 * u - d_hat.tau_d_hat[0];
  const double rd = g_.kpsi * e;
  const double tau_r = g_.m33 * g_.kr * (rd - r) - (g_.m11 - g_.m22) * u * v + g_.d33 * r - d_hat.tau_d_hat[2];
  xc_dot[0] = eu;
  diag[0] = eu;
  return Vec3(tau_u, 0.0, tau_r);
}

json PursuitLaw::to_json() const {
  return json{{"type", "pursuit_cpp"}, {"kp", g_.kp}, {"ku", g_.ku}, {"ki", g_.ki}, {"kpsi", g_.kpsi}, {"kr", g_.kr}};
}

}  // namespace usv::python
