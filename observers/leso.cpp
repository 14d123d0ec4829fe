// Equations: see observers/leso.hpp (docs/mathematics.md section 7).
#include "observers/leso.hpp"

#include <cmath>

#include "observers/eso_common.hpp"

namespace usv {

void LesoParams::validate(const std::string& path) const {
  require_positive(path, "omega0", omega0);
  require_one_of(path, "init", init, {"measured", "zero"});
  require_one_of(path, "tau_d_hat_form", tau_d_hat_form, {"corrected", "paper"});
}

Leso::Leso(const LesoParams& p, const VesselParams& nominal)
    : p_(p), m_(nominal), paper_form_(p.tau_d_hat_form == "paper") {
  for (int i = 0; i < 3; ++i) {
    const double w = p_.omega0[i];
    g1_[i] = 3.0 * w;
    g2_[i] = 3.0 * w * w;
    g3_[i] = w * w * w;
  }
}

void Leso::init_state(const VesselState& x0, double* xo) const { eso::init_state(x0, p_.init == "zero", xo); }

void Leso::evaluate(double, const VesselState& x, const double* xo, DisturbanceEstimate& est,
                    double* xo_dot) const {
  const CosSin cs = x.heading();  // formed once per stage, shared with the plant and controller
  const double c = cs.c, s = cs.s;
  double e1[3], z3_dot[3];
  for (int i = 0; i < 3; ++i) {
    e1[i] = x.eta[i] - xo[i];
    z3_dot[i] = g3_[i] * e1[i];
  }
  double F1[3];
  eso::f1_hat(m_, x, c, s, xo, F1);
  for (int i = 0; i < 3; ++i) {
    xo_dot[i] = xo[3 + i] + g1_[i] * e1[i];
    xo_dot[3 + i] = xo[6 + i] + F1[i] + g2_[i] * e1[i];
    xo_dot[6 + i] = z3_dot[i];
  }
  eso::tau_d_hat(m_, x.nu[2], c, s, xo, z3_dot, paper_form_, est);
}

void Leso::add_input(const VesselState& x, const Vec3& tau, const double*, double* xo_dot) const {
  eso::add_input(m_, x, tau, xo_dot);
}

bool Leso::state_estimate(const VesselState& x, const double* xo, Vec3& eta_hat, Vec3& nu_hat) const {
  eso::state_estimate(x, xo, eta_hat, nu_hat);
  return true;
}

json Leso::to_json() const {
  json j = write_params(p_);
  j["type"] = "leso";
  return j;
}

}  // namespace usv
