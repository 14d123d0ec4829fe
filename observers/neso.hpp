// Nonlinear extended state observer, section 3.2, eq. 16-19 (after ref. [42]).
#pragma once

#include <string>

#include "core/kernels/power.hpp"
#include "observers/eso_common.hpp"
#include "observers/observer.hpp"

namespace usv {

struct NesoParams {
  // Section 4.1 gains; alpha2, alpha3 are the exponents of chi2 and chi3
  // (section 4.1 prints them as "alpha1, alpha2").
  Vec3 gamma1{10, 10, 10};
  Vec3 gamma2{11, 6, 8};
  Vec3 gamma3{5, 7, 8};
  Vec3 alpha2{0.3, 0.5, 0.2};
  Vec3 alpha3{0.2, 0.5, 0.5};
  double fal_delta = 0.01;
  // z2^(0) = J(psi0) nu(0) ("measured") or 0 ("zero"); z1^(0) = eta(0), z3^(0) = 0.
  std::string init = "measured";
  // tau_d^ = M J^T z3^ ("corrected", inverts d = J M^-1 tau_d) or J^-1 M z3^ ("paper").
  std::string tau_d_hat_form = "corrected";

  template <class Self, class V>
  static void visit(Self& self, V& v) {
    v("gamma1", self.gamma1); v("gamma2", self.gamma2); v("gamma3", self.gamma3);
    v("alpha2", self.alpha2); v("alpha3", self.alpha3); v("fal_delta", self.fal_delta);
    v("init", self.init); v("tau_d_hat_form", self.tau_d_hat_form);
  }
  void validate(const std::string& path) const;
};

class Neso final : public Observer {
 public:
  Neso(const NesoParams& p, const VesselParams& nominal);
  int state_size() const override { return 9; }  // z1^, z2^, z3^
  void init_state(const VesselState& x0, double* xo) const override;
  void evaluate(double t, const VesselState& x, const double* xo, DisturbanceEstimate& est,
                double* xo_dot) const override;
  void add_input(const VesselState& x, const Vec3& tau, const double* xo, double* xo_dot) const override;
  bool state_estimate(const VesselState& x, const double* xo, Vec3& eta_hat, Vec3& nu_hat) const override;
  json to_json() const override;

 private:
  // gamma2 fal, gamma3 fal (eq. 17-18) of the channels with |e1| > delta:
  // sig powers, out of the inlined linear path of evaluate().
  [[gnu::noinline]] void fal_beyond_delta(const double e1[3], double g2chi2[3], double z3_dot[3]) const;

  NesoParams p_;
  eso::Model m_;
  bool paper_form_;
  Vec3 lin2_, lin3_;  // fal's linear-branch divisors delta^(1 - alpha), eq. 18
  Vec3 g2_lin2_, g3_lin3_;  // gamma2 / lin2_, gamma3 / lin3_ (the linear branch of gamma fal)
  // fal's powers |e|^alpha2, |e|^alpha3 (sqrt for 1/2, std::pow for 0.3; core/kernels/power.hpp).
  Power pow2_[3], pow3_[3];
};

}  // namespace usv
