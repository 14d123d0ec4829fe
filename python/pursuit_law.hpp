// The pursuit law of examples/python/prototype_controller.py written in C++,
// operation for operation: the same law in both languages, so that the cost of a
// controller written in Python is measured against the same law in C++
// (docs/python.md, "Cost of a Python controller"), and the adapter is checked by
// the two runs' agreement (python/tests/test_cost.py).
//
//   e = (xd - x, yd - y), w = (xd1, yd1) + kp e   (earth frame)
//   u_d = |w|, psi_d = atan2(w_y, w_x), e_psi = psi_d - psi wrapped to (-pi, pi]
//   tau_u = m11 (ku (u_d - u) + ki z) - m22 v r + d11 u - tau_du^,   z' = u_d - u
//   tau_r = m33 kr (kpsi e_psi - r) - (m11 - m22) u v + d33 r - tau_dr^
// on the nominal model (feedback linearisation of eq. 2-3); diagnostic channel e_u = u_d - u.
#pragma once

#include "controllers/controller.hpp"

namespace usv::python {

struct PursuitGains {
  double m11 = 0, m22 = 0, m33 = 0, d11 = 0, d33 = 0;  // the nominal model
  double kp = 0.5, ku = 1.0, ki = 0.05, kpsi = 1.5, kr = 3.0;
};

class PursuitLaw final : public Controller {
 public:
  PursuitLaw(const PursuitGains& g, const VirtualLawParams& /*guidance: not on the virtual law*/) : g_(g) {}
  int state_size() const override { return 1; }
  void init_state(const VesselState&, const RefPoint&, double* xc) const override { xc[0] = 0.0; }
  Vec3 compute(double t, const VesselState& x, const RefPoint& ref, const DisturbanceEstimate& d_hat,
               const double* xc, double* xc_dot, ControlDiagnostics& diag) const override;
  json to_json() const override;
  std::vector<std::string> diagnostic_channels() const override { return {"e_u"}; }

 private:
  PursuitGains g_;
};

}  // namespace usv::python
