// Nonlinear disturbance observer "ndob" in the body frame (docs/mathematics.md section 7),
// for M nu' = -C(nu) nu - D nu + tau + tau_d (eq. 2-3):
//   beta' = -K beta - K (-C(nu) nu - D nu + tau + K M nu)
//   tau_d^ = beta + K M nu,          K = diag(K), beta(0) = -K M nu(0) (tau_d^(0) = 0).
// Derivation: tau_d^' = beta' + K M nu'
//   = -K beta - K(-C nu - D nu + tau + K M nu) + K(-C nu - D nu + tau + tau_d)
//   = K (tau_d - beta - K M nu) = K (tau_d - tau_d^),
// so the estimate error e = tau_d - tau_d^ obeys e' = -K e + tau_d' (first-order
// lag of bandwidth K_i per channel: e -> 0 for constant tau_d, and for
// tau_d = A sin(w t) the steady-state error amplitude is A w / sqrt(w^2 + K_i^2);
// tests/observer_estimation_test.cpp checks this pointwise). The observer needs
// nu (measured, full-state feedback) but not nu'.
//
// tau_d^': the analytic rate K (tau_d - tau_d^) contains the unknown tau_d, so
// it is not available; the observer reports tau_d^' = 0 (the yaw laws use
// tau_dv^' in eq. 42: with ndob that term is dropped and acts as a bounded
// disturbance on s2). The closed-form alternatives all reduce to an estimate
// of tau_d' itself, which this observer does not have.
#pragma once

#include "observers/observer.hpp"

namespace usv {

struct NdobParams {
  Vec3 K{1.7, 1.7, 1.7};  // 1/s, per channel (docs/mathematics.md section 7: K = 1.7 I)

  template <class Self, class V>
  static void visit(Self& self, V& v) { v("K", self.K); }
  void validate(const std::string& path) const;
};

class Ndob final : public Observer {
 public:
  Ndob(const NdobParams& p, const VesselParams& nominal);
  int state_size() const override { return 3; }  // beta
  void init_state(const VesselState& x0, double* xo) const override;
  void evaluate(double t, const VesselState& x, const double* xo, DisturbanceEstimate& est,
                double* xo_dot) const override;
  void add_input(const VesselState& x, const Vec3& tau, const double* xo, double* xo_dot) const override;
  json to_json() const override;

 private:
  NdobParams p_;
  Vec3 mass_diag_;  // diag M = (m11, m22, m33)
  Vec3 km_;  // diag K M
  VesselParams v_;
};

}  // namespace usv
