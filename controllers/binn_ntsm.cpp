#include "controllers/binn_ntsm.hpp"

#include <cmath>

#include "controllers/yaw_channel.hpp"
#include "core/math.hpp"

namespace usv {

void BinnNtsmParams::validate(const std::string& path) const {
  guidance.validate(path);
  require_positive(path, "beta1", beta1);
  require_positive(path, "beta2", beta2);
  require_odd_ratio(path, "p1", p1, "q1", q1);
  require_odd_ratio(path, "p2", p2, "q2", q2);
  require_positive(path, "lambda1", lambda1);
  require_positive(path, "lambda2", lambda2);
  require_positive(path, "A1", A1); require_positive(path, "B1", B1); require_positive(path, "D1", D1);
  require_positive(path, "A2", A2); require_positive(path, "B2", B2); require_positive(path, "D2", D2);
  require_positive(path, "sat_delta", sat_delta);
  require_normal_positive(path, "b_min", b_min);  // 1 / b is formed (yaw_channel)
  require_positive(path, "T_f", T_f);
  require_one_of(path, "derivatives", derivatives, {"binn", "exact", "filtered"});
  require_one_of(path, "binn_init", binn_init, {"zero", "steady"});
  require_one_of(path, "eq42_coefficient", eq42_coefficient, {"corrected", "paper"});
}

BinnNtsm::BinnNtsm(const BinnNtsmParams& p, const ControllerContext& ctx, std::string type)
    : VirtualLawController(p, ctx), type_(std::move(type)) {
  mode_ = p_.derivatives == "exact" ? DerivativeMode::exact
        : p_.derivatives == "filtered" ? DerivativeMode::filtered : DerivativeMode::binn;
  steady_init_ = p_.binn_init == "steady";
  // validate(): p, q odd positive with p > q (the paper's condition). 2q - p is
  // positive for p/q < 2; for p/q >= 2 the reaching power is a negative one
  // (std::pow). Any int pair is formed in 64 bits: 2q and 3p overflow int for
  // p, q near INT_MAX, and 2q - p itself lies in (-p, q), so fits in int.
  surge_pow_ = Power(p_.p1, p_.q1);
  surge_reach_pow_ = Power(static_cast<int>(2LL * p_.q1 - p_.p1), p_.q1);
  surge_reach_coef_ = p_.q1 / (p_.beta1 * p_.p1);  // eq. 31: (1/beta1)(q1/p1)
  yaw_pow_ = Power(p_.p2, p_.q2);
  surge_5_3_ = 3LL * p_.p1 == 5LL * p_.q1;  // then 2 - p1/q1 = 1/3
  yaw_5_3_ = 3LL * p_.p2 == 5LL * p_.q2;
  yaw_reach_pow_ = Power(static_cast<int>(2LL * p_.q2 - p_.p2), p_.q2);
  m11_surge_reach_coef_ = model_.m11 * surge_reach_coef_;
  boundary_layer_ = BoundaryLayer(p_.sat_delta);
  yaw_reach_coef_ = p_.eq42_coefficient == "paper" ? p_.beta2 * p_.q2 / p_.p2    // eq. 42 as printed
                                                   : p_.q2 / (p_.beta2 * p_.p2);  // docs/mathematics.md section 5
}

std::vector<std::string> BinnNtsm::own_channels() const {
  if (mode_ == DerivativeMode::filtered) return {"Fu", "Fv", "b"};
  return {"Xu", "Xv", "b"};
}

void BinnNtsm::init_state(const VesselState& x0, const RefPoint& ref0, double* xc) const {
  xc[0] = 0.0;  // the integral of eq. 27 starts at 0
  const VirtualLaw w = virtual_law(law_, x0, ref0);
  if (mode_ == DerivativeMode::filtered) {
    xc[1] = w.alpha_u;  // filters start at their input: no initial transient
    xc[2] = w.omega;
  } else if (steady_init_) {
    xc[1] = shunting_steady_state(p_.A1, p_.B1, p_.D1, w.alpha_u);
    xc[2] = shunting_steady_state(p_.A2, p_.B2, p_.D2, w.omega);
  } else {
    xc[1] = 0.0;  // paper silent: X(0) = 0
    xc[2] = 0.0;
  }
}

template <bool WithDiagnostics>
[[gnu::always_inline]] inline
Vec3 BinnNtsm::law(const VesselState& x, const RefPoint& ref, const DisturbanceEstimate& dh, const double* xc,
                   double* xc_dot, ControlDiagnostics* diag) const {
  const double m11 = model_.m11, m22 = model_.m22;
  const double d11 = model_.d11;
  const double u = x.nu[0], v = x.nu[1], r = x.nu[2];
  const double xi = xc[0], X1 = xc[1], X2 = xc[2];  // integral of ue, Xu or Fu, Xv or Fv

  const VirtualLaw w = virtual_law(law_, x, ref);  // eq. 8-11, 38
  const double ue = u - w.alpha_u;                 // eq. 10
  const double ve = v - w.alpha_v;

  // BINN (eq. 29, 39) or command filter: the state derivatives.
  double Xu_dot, Xv_dot;
  if (mode_ == DerivativeMode::filtered) {
    Xu_dot = (w.alpha_u - X1) / p_.T_f;
    Xv_dot = (w.omega - X2) / p_.T_f;
  } else {
    Xu_dot = shunting_rate(p_.A1, p_.B1, p_.D1, X1, w.alpha_u);
    Xv_dot = shunting_rate(p_.A2, p_.B2, p_.D2, X2, w.omega);
  }
  // xc_dot and diag are written last: a store through them could alias the
  // inputs as far as the compiler knows and would force every later read of
  // x, ref, dh and the gains to reload.

  // Surge, eq. 27 and 31 (alpha_u' := Xu' unless exact).
  const double alpha_u_dot = mode_ == DerivativeMode::exact ? w.alpha_u_dot : Xu_dot;
  // ve' (yaw) does not depend on tau_u: with both surfaces at the paper's 5/3,
  // the two cube roots in one SSE2 pass (sig_pair_5_3_two, bit for bit the two
  // sig_pair_5_3 calls).
  SigPair su, sy;
  if (surge_5_3_ && yaw_5_3_) {
    sig_pair_5_3_two(ue, yaw_v_dot(model_, yaw_k_, x, dh) - w.alpha_v_dot, su, sy);
  } else {
    su = surge_5_3_ ? sig_pair_5_3(ue)  // sig^(p1/q1), sig^(2 - p1/q1)
                    : sig_pair(ue, surge_pow_, surge_reach_pow_);
  }
  const double s1 = xi + p_.beta1 * su.first;
  // The terms from the cube roots last: they arrive last (the end of the dependency chain).
  const double tau_u = -m22 * v * r + d11 * u + m11 * alpha_u_dot - dh.tau_d_hat[0] -
                       m11_surge_reach_coef_ * su.second - p_.lambda1 * boundary_layer_(s1);

  // Yaw, eq. 36-43 (omega' := Xv' unless exact).
  const YawChannel y = yaw_channel(model_, yaw_k_, x, w, dh, tau_u, p_.b_min);
  if (!(surge_5_3_ && yaw_5_3_)) sy = yaw_5_3_ ? sig_pair_5_3(y.ve_dot) : sig_pair(y.ve_dot, yaw_pow_, yaw_reach_pow_);
  const double s2 = ve + p_.beta2 * sy.first;
  const double omega_dot = mode_ == DerivativeMode::exact ? omega_rate(law_, x, ref, w, y.u_dot, y.v_dot) : Xv_dot;
  const double h = yaw_h(y, model_, yaw_k_, x, w, dh, alpha_u_dot, omega_dot,
                         yaw_reach_coef_ * sy.second);  // eq. 42
  // eq. 43, h's term (the latest) last.
  const double tau_r = -p_.lambda2 * boundary_layer_(s2) - dh.tau_d_hat[2] - h * y.inv_b;

  xc_dot[0] = ue;
  xc_dot[1] = Xu_dot;
  xc_dot[2] = Xv_dot;
  if constexpr (WithDiagnostics) {
    fill_diagnostics(*diag, w, ue, ve, s1, s2, y.guarded);
    (*diag)[kVirtualLawChannels] = X1;
    (*diag)[kVirtualLawChannels + 1] = X2;
    (*diag)[kVirtualLawChannels + 2] = y.b_raw;
  }
  return {tau_u, 0.0, tau_r};
}

// Each instance has one caller, into which it is inlined.
Vec3 BinnNtsm::compute(double, const VesselState& x, const RefPoint& ref, const DisturbanceEstimate& d_hat,
                       const double* xc, double* xc_dot, ControlDiagnostics& diag) const {
  return law<true>(x, ref, d_hat, xc, xc_dot, &diag);
}
Vec3 BinnNtsm::compute_stage(double, const VesselState& x, const RefPoint& ref, const DisturbanceEstimate& d_hat,
                             const double* xc, double* xc_dot) const {
  return law<false>(x, ref, d_hat, xc, xc_dot, nullptr);
}

json BinnNtsm::to_json() const {
  json j = write_params(p_);
  j["type"] = type_;
  return j;
}

}  // namespace usv
