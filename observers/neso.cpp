#include "observers/neso.hpp"

#include <cmath>

#include "core/math.hpp"
#include "observers/eso_common.hpp"

namespace usv {

void NesoParams::validate(const std::string& path) const {
  require_positive(path, "gamma1", gamma1);
  require_positive(path, "gamma2", gamma2);
  require_positive(path, "gamma3", gamma3);
  require_positive(path, "alpha2", alpha2);
  require_positive(path, "alpha3", alpha3);
  for (int i = 0; i < 3; ++i) {
    if (alpha2[i] >= 1) fail_key(path, "alpha2", "entries must lie in (0, 1) (eq. 18)");
    if (alpha3[i] >= 1) fail_key(path, "alpha3", "entries must lie in (0, 1) (eq. 18)");
  }
  require_positive(path, "fal_delta", fal_delta);
  require_one_of(path, "init", init, {"measured", "zero"});
  require_one_of(path, "tau_d_hat_form", tau_d_hat_form, {"corrected", "paper"});
}

Neso::Neso(const NesoParams& p, const VesselParams& nominal)
    : p_(p), m_(nominal), paper_form_(p.tau_d_hat_form == "paper") {
  for (int i = 0; i < 3; ++i) {
    lin2_[i] = std::pow(p_.fal_delta, 1.0 - p_.alpha2[i]);
    lin3_[i] = std::pow(p_.fal_delta, 1.0 - p_.alpha3[i]);
    g2_lin2_[i] = p_.gamma2[i] / lin2_[i];
    g3_lin3_[i] = p_.gamma3[i] / lin3_[i];
    pow2_[i] = Power(p_.alpha2[i]);
    pow3_[i] = Power(p_.alpha3[i]);
  }
}

void Neso::init_state(const VesselState& x0, double* xo) const {
  eso::init_state(x0, p_.init == "zero", xo);
}

void Neso::evaluate(double, const VesselState& __restrict x, const double* __restrict z, DisturbanceEstimate& __restrict est,
                    double* __restrict xo_dot) const {
  const CosSin cs = x.heading();  // formed once per stage, shared with the plant and controller
  const double c = cs.c, s = cs.s;

  // The state z (z1^, z2^, z3^), its derivative xo_dot and est do not overlap
  // (__restrict: the closed loop hands disjoint slices of its vectors), so the
  // stores below need not force the compiler to reload or copy the inputs.

  // gamma fal (eq. 17-18); on fal's linear branch gamma e / delta^(1-a) with the
  // quotient gamma / delta^(1-a) formed at construction (one multiplication
  // instead of a division and a multiplication, equal up to rounding).
  // Every channel on the linear branch first, without a branch per channel
  // (a converged observer's |e1| stays below delta), then the channels beyond
  // delta redone out of line: the same values.
  const double delta = p_.fal_delta;
  double e1[3], g2chi2[3], z3_dot[3];
  bool all_linear = true;
#pragma GCC unroll 3  // three channels: e1, g2chi2, z3_dot stay in registers
  for (int i = 0; i < 3; ++i) {
    e1[i] = x.eta[i] - z[i];
    all_linear &= std::fabs(e1[i]) <= delta;
    g2chi2[i] = g2_lin2_[i] * e1[i];
    z3_dot[i] = g3_lin3_[i] * e1[i];  // eq. 17
  }
  if (!all_linear) fal_beyond_delta(e1, g2chi2, z3_dot);
  double F1[3];
  eso::f1_hat(m_, x, c, s, z, F1);  // eq. 16-17
  for (int i = 0; i < 3; ++i) {
    xo_dot[i] = z[3 + i] + p_.gamma1[i] * e1[i];
    xo_dot[3 + i] = z[6 + i] + F1[i] + g2chi2[i];
    xo_dot[6 + i] = z3_dot[i];
  }
  eso::tau_d_hat(m_, x.nu[2], c, s, z, z3_dot, paper_form_, est);
}

void Neso::fal_beyond_delta(const double e1[3], double g2chi2[3], double z3_dot[3]) const {
  for (int i = 0; i < 3; ++i) {
    if (std::fabs(e1[i]) <= p_.fal_delta) continue;
    g2chi2[i] = p_.gamma2[i] * sig(e1[i], pow2_[i]);
    z3_dot[i] = p_.gamma3[i] * sig(e1[i], pow3_[i]);  // eq. 17
  }
}

void Neso::add_input(const VesselState& __restrict x, const Vec3& __restrict tau, const double*,
                     double* __restrict xo_dot) const {
  eso::add_input(m_, x, tau, xo_dot);  // F2 tau = J M^-1 tau
}

bool Neso::state_estimate(const VesselState& x, const double* xo, Vec3& eta_hat, Vec3& nu_hat) const {
  eso::state_estimate(x, xo, eta_hat, nu_hat);
  return true;
}

json Neso::to_json() const {
  json j = write_params(p_);
  j["type"] = "neso";
  return j;
}

}  // namespace usv
