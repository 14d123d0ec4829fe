// Baseline "nftsm": non-singular fast terminal sliding mode, RECONSTRUCTED after
// the paper's ref. [45] (Xu & Liu, "Finite Time Trajectory Tracking with
// Full-State Feedback of Underactuated USV Based on Nonsingular Fast Terminal
// Sliding Mode", JMSE 2022, 10, 1845), whose equations are not available to us.
// This is the standard NFTSM surface on the error variables of the proposed
// controller (docs/mathematics.md section 6), not a transcription of ref. [45].
//
// Surface, per channel:  s = e + ka sig^(g/h)(e) + kb sig^(p/q)(e'),
//   p, q odd positive with 1 < p/q < 2 (non-singular: the control contains
//   |e'|^(2-p/q), never a negative power), g, h positive integers with g/h > p/q
//   (the "fast" term dominates far from e = 0). sig^a(x) = sign(x)|x|^a.
//   Surge: e = ∫ue dt (integral starts at 0), e' = ue, e'' = ue'.
//   Yaw:   e = ve, e' = ve', e'' = ve''.
// With ka = 0 both surfaces are exactly the NTSM surfaces of eq. 27 / 36
// (kb = beta), and the laws below reduce to eq. 31 / 43 with exact derivatives.
//
// s' = e' (1 + ka (g/h) |e|^(g/h-1)) + kb (p/q) |e'|^(p/q-1) e''. Choosing
//   e'' = -(1/(kb p/q)) (1 + ka (g/h)|e|^(g/h-1)) sig^(2-p/q)(e') - lambda sat(s) / scale
// (note |e'|^(p/q-1) sig^(2-p/q)(e') = e') cancels the first term and leaves
//   s' = -kb (p/q) |e'|^(p/q-1) lambda sat(s) / scale,
// scale = m11 for surge, m22 m33 / b for yaw (b = m22 alpha_u - m11 u), exactly as
// the proposed law (docs/mathematics.md section 5). With the plant (eq. 3) and exact alpha_u',
// omega' (docs/mathematics.md section 2):
//   tau_u = -m22 v r + d11 u + m11 alpha_u'
//           - m11 (q1/(kb1 p1)) (1 + ka1 (g1/h1)|∫ue|^(g1/h1-1)) sig^(2-p1/q1)(ue)
//           - lambda1 sat(s1) - tau_du^
//   tau_r = -h / b - lambda2 sat(s2) - tau_dr^,
//   h = h0 + m22 m33 (q2/(kb2 p2)) (1 + ka2 (g2/h2)|ve|^(g2/h2-1)) sig^(2-p2/q2)(ve'),
// with m22 m33 ve'' = b (tau_r + tau_dr) + h0 (the yaw algebra of eq. 40-42, shared
// with every controller: controllers/yaw_channel.hpp). The identities
//   s1' = -kb1 (p1/q1) |ue|^(p1/q1-1) lambda1 sat(s1) / m11
//   s2' = -kb2 (p2/q2) |ve'|^(p2/q2-1) b lambda2 sat(s2) / (m22 m33)
// hold exactly with the ideal observer (tests/baseline_identity_test.cpp).
// Same b guard (|b| >= b_min, sign kept) as the proposed law.
#pragma once

#include <string>

#include "controllers/virtual_law_controller.hpp"

namespace usv {

struct NftsmParams {
  VirtualLawOverride guidance;  // k1, k2, D, eq38_cross_gains: only to override the scenario's
  // Defaults: the proposed law's section 4.1 gains (kb = beta, p/q = 5/3,
  // lambda) plus the fast terms ka = 1, g/h = 9/5 > 5/3.
  double ka1 = 1.0, kb1 = 5.0;
  double ka2 = 1.0, kb2 = 1.0;
  int g1 = 9, h1 = 5, p1 = 5, q1 = 3;
  int g2 = 9, h2 = 5, p2 = 5, q2 = 3;
  double lambda1 = 3e4, lambda2 = 2e4;
  double sat_delta = 0.1;  // eq. 32
  double b_min = 1.0;      // guard on b = m22 alpha_u - m11 u

  template <class Self, class V>
  static void visit(Self& self, V& v) {
    VirtualLawOverride::visit(self.guidance, v);
    v("ka1", self.ka1); v("kb1", self.kb1); v("ka2", self.ka2); v("kb2", self.kb2);
    v("g1", self.g1); v("h1", self.h1); v("p1", self.p1); v("q1", self.q1);
    v("g2", self.g2); v("h2", self.h2); v("p2", self.p2); v("q2", self.q2);
    v("lambda1", self.lambda1); v("lambda2", self.lambda2);
    v("sat_delta", self.sat_delta); v("b_min", self.b_min);
  }
  void validate(const std::string& path) const;
};

class Nftsm final : public VirtualLawController<NftsmParams> {
 public:
  Nftsm(const NftsmParams& p, const ControllerContext& ctx);
  int state_size() const override { return 1; }  // [integral of ue]
  void init_state(const VesselState&, const RefPoint&, double* xc) const override { xc[0] = 0.0; }
  Vec3 compute(double t, const VesselState& x, const RefPoint& ref, const DisturbanceEstimate& d_hat,
               const double* xc, double* xc_dot, ControlDiagnostics& diag) const override;
  json to_json() const override;

 protected:
  std::vector<std::string> own_channels() const override { return {"b"}; }  // before its guard

 private:
  // Fixed at construction: the fast exponent g/h, the surface exponent p/q, the
  // reaching exponent 2 - p/q and the reaching coefficient q/(kb p), per channel.
  double surge_fast_exp_, surge_exp_, surge_reach_exp_, surge_reach_coef_;
  double yaw_fast_exp_, yaw_exp_, yaw_reach_exp_, yaw_reach_coef_;
};

}  // namespace usv
