// The proposed controller: non-singular terminal sliding mode with a
// biologically inspired neural network (BINN), section 3.3, eq. 27-43.
#pragma once

#include <string>

#include "controllers/virtual_law_controller.hpp"
#include "core/kernels/power.hpp"

namespace usv {

// How alpha_u' and omega' are obtained in the control laws (docs/mathematics.md section 3).
//  binn:     paper-literal, alpha_u' := Xu' (eq. 30), omega' := Xv' (eq. 39, 42)
//  exact:    analytic alpha_u', omega' by forward-mode AD of eq. 38
//  filtered: first-order command filter, F' = (in - F)/T_f, alpha_u' := Fu', omega' := Fv'
enum class DerivativeMode { binn, exact, filtered };

struct BinnNtsmParams {
  VirtualLawOverride guidance;  // k1, k2, D, eq38_cross_gains: only to override the scenario's
  double beta1 = 5.0, beta2 = 1.0;
  int p1 = 5, q1 = 3, p2 = 5, q2 = 3;
  double lambda1 = 3e4, lambda2 = 2e4;
  double A1 = 10, B1 = 2, D1 = 2;  // surge neuron (eq. 29)
  double A2 = 4, B2 = 7, D2 = 7;   // sway neuron (eq. 39)
  double sat_delta = 0.1;          // eq. 32
  double b_min = 1.0;              // guard on b = m22 alpha_u - m11 u
  std::string derivatives = "binn";  // "binn" | "exact" | "filtered" (DerivativeMode)
  double T_f = 0.05;               // command-filter time constant (filtered mode), s
  std::string binn_init = "zero";  // "zero" (X(0) = 0) or "steady" (steady state of the initial input)
  // eq. 42 reaching coefficient: "corrected" q2/(beta2 p2), or "paper" beta2 q2/p2.
  std::string eq42_coefficient = "corrected";

  template <class Self, class V>
  static void visit(Self& self, V& v) {
    VirtualLawOverride::visit(self.guidance, v);
    v("beta1", self.beta1); v("beta2", self.beta2);
    v("p1", self.p1); v("q1", self.q1); v("p2", self.p2); v("q2", self.q2);
    v("lambda1", self.lambda1); v("lambda2", self.lambda2);
    v("A1", self.A1); v("B1", self.B1); v("D1", self.D1);
    v("A2", self.A2); v("B2", self.B2); v("D2", self.D2);
    v("sat_delta", self.sat_delta); v("b_min", self.b_min);
    v("derivatives", self.derivatives); v("T_f", self.T_f); v("binn_init", self.binn_init);
    v("eq42_coefficient", self.eq42_coefficient);
  }
  void validate(const std::string& path) const;
};

class BinnNtsm final : public VirtualLawController<BinnNtsmParams> {
 public:
  BinnNtsm(const BinnNtsmParams& p, const ControllerContext& ctx, std::string type = "binn_ntsm");
  int state_size() const override { return 3; }  // [integral of ue, Xu or Fu, Xv or Fv]
  void init_state(const VesselState& x0, const RefPoint& ref0, double* xc) const override;
  Vec3 compute(double t, const VesselState& x, const RefPoint& ref, const DisturbanceEstimate& d_hat,
               const double* xc, double* xc_dot, ControlDiagnostics& diag) const override;
  Vec3 compute_stage(double t, const VesselState& x, const RefPoint& ref, const DisturbanceEstimate& d_hat,
                     const double* xc, double* xc_dot) const override;
  json to_json() const override;
  DerivativeMode mode() const { return mode_; }

 protected:
  // Xu, Xv (BINN activities; Fu, Fv in filtered mode) and b before its guard.
  std::vector<std::string> own_channels() const override;

 private:
  // The control law (eq. 27-43), writing the diagnostics when WithDiagnostics.
  template <bool WithDiagnostics>
  Vec3 law(const VesselState& x, const RefPoint& ref, const DisturbanceEstimate& dh, const double* xc,
           double* xc_dot, ControlDiagnostics* diag) const;

  std::string type_;
  DerivativeMode mode_;
  bool steady_init_;  // binn_init "steady"
  // Fixed at construction: the powers p/q of the surfaces (eq. 27, 36) and 2 - p/q
  // = (2q - p)/q of the reaching terms, as exact rationals (both from one cbrt
  // for q = 3, core/kernels/power.hpp), and the reaching coefficients (eq. 31:
  // q1/(beta1 p1); eq. 42).
  Power surge_pow_, surge_reach_pow_, yaw_pow_, yaw_reach_pow_;
  bool surge_5_3_, yaw_5_3_;  // p/q = 5/3 (the paper's): sig_pair_5_3, no dispatch on the forms
  double surge_reach_coef_, yaw_reach_coef_;
  double m11_surge_reach_coef_;  // m11 surge_reach_coef_ (the product eq. 31 formed per call)
  BoundaryLayer boundary_layer_;  // sat(s, sat_delta) of eq. 32 (core/math.hpp)
};

}  // namespace usv
