// Equations: see controllers/nftsm.hpp (reconstructed NFTSM, docs/mathematics.md section 6).
#include "controllers/nftsm.hpp"

#include <cmath>

#include "controllers/yaw_channel.hpp"
#include "core/math.hpp"

namespace usv {

namespace {
// p, q odd with 1 < p/q < 2; g, h positive with g/h > p/q.
void require_nftsm_exponents(const std::string& path, const char* gk, int g, const char* hk, int h,
                             const char* pk, int p, const char* qk, int q) {
  require_odd_ratio(path, pk, p, qk, q);  // odd positive, p > q
  if (!(p < 2LL * q))
    fail_key(path, pk, std::string("must satisfy ") + pk + "/" + qk + " < 2 (got " + std::to_string(p) + "/" +
                           std::to_string(q) + ")");
  if (g <= 0) fail_key(path, gk, "must be a positive integer (got " + std::to_string(g) + ")");
  if (h <= 0) fail_key(path, hk, "must be a positive integer (got " + std::to_string(h) + ")");
  if (!(static_cast<long>(g) * q > static_cast<long>(p) * h))
    fail_key(path, gk, std::string("must satisfy ") + gk + "/" + hk + " > " + pk + "/" + qk + " (got " +
                           std::to_string(g) + "/" + std::to_string(h) + " <= " + std::to_string(p) + "/" +
                           std::to_string(q) + ")");
}
}  // namespace

void NftsmParams::validate(const std::string& path) const {
  guidance.validate(path);
  require_nonnegative(path, "ka1", ka1);
  require_positive(path, "kb1", kb1);
  require_nonnegative(path, "ka2", ka2);
  require_positive(path, "kb2", kb2);
  require_nftsm_exponents(path, "g1", g1, "h1", h1, "p1", p1, "q1", q1);
  require_nftsm_exponents(path, "g2", g2, "h2", h2, "p2", p2, "q2", q2);
  require_positive(path, "lambda1", lambda1);
  require_positive(path, "lambda2", lambda2);
  require_positive(path, "sat_delta", sat_delta);
  require_normal_positive(path, "b_min", b_min);  // 1 / b is formed (yaw_channel)
}

Nftsm::Nftsm(const NftsmParams& p, const ControllerContext& ctx)
    : VirtualLawController(p, ctx) {
  surge_fast_exp_ = static_cast<double>(p_.g1) / p_.h1;
  surge_exp_ = static_cast<double>(p_.p1) / p_.q1;
  surge_reach_exp_ = 2.0 - surge_exp_;
  surge_reach_coef_ = p_.q1 / (p_.kb1 * p_.p1);
  yaw_fast_exp_ = static_cast<double>(p_.g2) / p_.h2;
  yaw_exp_ = static_cast<double>(p_.p2) / p_.q2;
  yaw_reach_exp_ = 2.0 - yaw_exp_;
  yaw_reach_coef_ = p_.q2 / (p_.kb2 * p_.p2);
}

Vec3 Nftsm::compute(double, const VesselState& x, const RefPoint& ref, const DisturbanceEstimate& dh,
                    const double* xc, double* xc_dot, ControlDiagnostics& diag) const {
  const double m11 = model_.m11, m22 = model_.m22, m33 = model_.m33;
  const double u = x.nu[0], v = x.nu[1], r = x.nu[2];

  const VirtualLaw w = virtual_law(law_, x, ref);  // eq. 8-11, 38 (exact derivatives)
  const double ue = u - w.alpha_u;
  const double ve = v - w.alpha_v;
  xc_dot[0] = ue;

  // Surge: e = ∫ue, e' = ue.
  const double e1 = xc[0];
  const double s1 = e1 + p_.ka1 * sig(e1, surge_fast_exp_) + p_.kb1 * sig(ue, surge_exp_);
  const double fast1 = 1.0 + p_.ka1 * surge_fast_exp_ * abs_pow(e1, surge_fast_exp_ - 1.0);
  const double tau_u = -m22 * v * r + model_.d11 * u + m11 * w.alpha_u_dot - m11 * surge_reach_coef_ * fast1 * sig(ue, surge_reach_exp_) -
                       p_.lambda1 * sat(s1, p_.sat_delta) - dh.tau_d_hat[0];

  // Yaw: e = ve, e' = ve'; m22 m33 ve'' = b (tau_r + tau_dr) + h0.
  const YawChannel y = yaw_channel(model_, yaw_k_, x, w, dh, tau_u, p_.b_min);
  const double s2 = ve + p_.ka2 * sig(ve, yaw_fast_exp_) + p_.kb2 * sig(y.ve_dot, yaw_exp_);
  const double fast2 = 1.0 + p_.ka2 * yaw_fast_exp_ * abs_pow(ve, yaw_fast_exp_ - 1.0);
  const double h0 = yaw_h(y, model_, yaw_k_, x, w, dh, w.alpha_u_dot, omega_rate(law_, x, ref, w, y.u_dot, y.v_dot));
  const double h = h0 + m22 * m33 * yaw_reach_coef_ * fast2 * sig(y.ve_dot, yaw_reach_exp_);
  const double tau_r = -h * y.inv_b - p_.lambda2 * sat(s2, p_.sat_delta) - dh.tau_d_hat[2];

  fill_diagnostics(diag, w, ue, ve, s1, s2, y.guarded);
  diag[kVirtualLawChannels] = y.b_raw;
  return {tau_u, 0.0, tau_r};
}

json Nftsm::to_json() const {
  json j = write_params(p_);
  j["type"] = "nftsm";
  return j;
}

}  // namespace usv
