#include "controllers/virtual_control.hpp"

#include <unsupported/Eigen/AutoDiff>

namespace usv {

double omega_rate(const VirtualLawGains& p, const VesselState& x, const RefPoint& ref,
                  const VirtualLaw& w, double u_dot, double v_dot) {
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;
  const double u = x.nu[0], v = x.nu[1], r = x.nu[2];
  // Each input carries its time derivative as the single AD direction.
  const double xe_dd = u_dot * w.c - u * r * w.s - v_dot * w.s - v * r * w.c - ref.xd2;
  const double ye_dd = u_dot * w.s + u * r * w.c + v_dot * w.c - v * r * w.s - ref.yd2;
  auto seed = [](double val, double dot) { return AD(val, Eigen::Matrix<double, 1, 1>(dot)); };
  const AD xe = seed(w.xe, w.xe_dot), ye = seed(w.ye, w.ye_dot);
  const AD xe_dot = seed(w.xe_dot, xe_dd), ye_dot = seed(w.ye_dot, ye_dd);
  const AD xd2 = seed(ref.xd2, ref.xd3), yd2 = seed(ref.yd2, ref.yd3);
  AD ax_dot, ay_dot;
  eq38_brackets(xe, ye, xe_dot, ye_dot, xd2, yd2, p, ax_dot, ay_dot);
  // omega = cos(psi) ay' - sin(psi) ax', psi' = r.
  return -r * w.s * ay_dot.value() + w.c * ay_dot.derivatives()[0] - r * w.c * ax_dot.value() -
         w.s * ax_dot.derivatives()[0];
}

}  // namespace usv
