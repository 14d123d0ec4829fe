// Baseline "original SMC" of the paper's comparison (docs/mathematics.md section 6): the same
// virtual law (eq. 8-11), linear sliding surfaces, switching reaching terms,
// exact derivatives and the same observer compensation as the proposed law.
//
// The paper prints no equations or gains for its "original SMC"; the design
// below is the textbook linear-surface SMC on the error variables of the
// proposed controller, derived here (all derivatives exact, tau_d^ from the
// observer):
//
// Surge (cf. eq. 27-31):  s1 = ue + c1 ∫ue dt  (integral starts at 0),
//   s1' = ue' + c1 ue,  m11 ue' = m22 v r - d11 u + tau_u + tau_du - m11 alpha_u'  (eq. 3, 10)
//   tau_u = -m22 v r + d11 u + m11 (alpha_u' - c1 ue) - k1s sw(s1) - tau_du^
//   => m11 s1' = -k1s sw(s1) + (tau_du - tau_du^):  s1' = -k1s sw(s1) / m11 with the ideal observer.
//
// Yaw (cf. eq. 36-43):    s2 = ve' + c2 ve,  ve' = v' - alpha_v'.
//   Differentiating ve' along eq. 3 (the algebra of eq. 40-42, controllers/yaw_channel.hpp):
//   m22 m33 ve'' = b (tau_r + tau_dr) + h0,  b = m22 alpha_u - m11 u,
//   h0 = m22 alpha_u ((m11 - m22) u v - d33 r) + m22 m33 (r alpha_u' - omega')
//        - d22 m33 v' - m11 m33 u' r + m11 d33 u r + m11 (m22 - m11) u^2 v + m33 tau_dv^'
//   (eq. 42 without its reaching term, with exact alpha_u', omega').
//   tau_r = -(h0 + m22 m33 c2 ve') / b - k2s sw(s2) - tau_dr^
//   => m22 m33 s2' = -b k2s sw(s2) + b (tau_dr - tau_dr^):
//      s2' = -b k2s sw(s2) / (m22 m33) with the ideal observer.
//   The switching gains k1s [N] and k2s [N m] therefore sit where lambda1,
//   lambda2 sit in eq. 31 / 43, so the gains of the two designs compare directly.
//   As in eq. 43, the yaw reaching term stabilises only where b > 0
//   (u < (m22/m11) alpha_u, true near the reference since m22 > m11); |b| is
//   guarded by b_min keeping its sign, and the guarded steps are counted.
//
// sw(s) = sign(s) ("switching": "sign", default, the original SMC) or
// sat(s) = clamp(s / sat_delta, -1, 1) (eq. 32, "sat").
#pragma once

#include <string>

#include "controllers/virtual_law_controller.hpp"

namespace usv {

struct SmcParams {
  VirtualLawOverride guidance;       // k1, k2, D, eq38_cross_gains: only to override the scenario's
  double c1 = 0.5;                   // surge surface s1 = ue + c1 ∫ue, 1/s
  double c2 = 0.5;                   // yaw surface s2 = ve' + c2 ve, 1/s
  // Defaults (the paper prints none): k1s, k2s exceed the section 4.1
  // disturbance bounds (|tau_du| <= 2e3 N, |tau_dr| <= 2e4 N m) and hence any
  // residual tau_d - tau_d^ there (paper_straight also tracks with observer
  // "none"); the reaching time of s1 from |s1(0)| ~ 11 m/s on paper_straight is
  // m11 |s1(0)| / k1s ~ 13 s. c1 = c2 = 0.5 1/s: on the surfaces ue and ve
  // decay with time constant 2 s. With the ideal observer paper_straight settles
  // (e_p < 1 m) at 40.8 s. k1s = 3e4, k2s = 2e4 (the proposed law's lambda1,
  // lambda2) also track but settle only at ~94 s.
  double k1s = 1e5;                  // surge switching gain, N
  double k2s = 1e5;                  // yaw switching gain, N m
  std::string switching = "sign";    // "sign" (original SMC) or "sat" (eq. 32)
  double sat_delta = 0.1;            // boundary layer of "sat"
  double b_min = 1.0;                // guard on b = m22 alpha_u - m11 u

  template <class Self, class V>
  static void visit(Self& self, V& v) {
    VirtualLawOverride::visit(self.guidance, v);
    v("c1", self.c1); v("c2", self.c2);
    v("k1s", self.k1s); v("k2s", self.k2s);
    v("switching", self.switching); v("sat_delta", self.sat_delta);
    v("b_min", self.b_min);
  }
  void validate(const std::string& path) const;
};

class Smc final : public VirtualLawController<SmcParams> {
 public:
  Smc(const SmcParams& p, const ControllerContext& ctx);
  int state_size() const override { return 1; }  // [integral of ue]
  void init_state(const VesselState&, const RefPoint&, double* xc) const override { xc[0] = 0.0; }
  Vec3 compute(double t, const VesselState& x, const RefPoint& ref, const DisturbanceEstimate& d_hat,
               const double* xc, double* xc_dot, ControlDiagnostics& diag) const override;
  json to_json() const override;
  // sw(s): sign(s) or sat(s, sat_delta).
  double switching(double s) const;

 protected:
  std::vector<std::string> own_channels() const override { return {"b"}; }  // before its guard

 private:
  bool use_sat_;  // switching "sat"
};

}  // namespace usv
