// Linear extended state observer "leso" (docs/mathematics.md section 7): the NESO of
// eq. 16-19 with fal replaced by the identity and the gains set by bandwidth
// parameterisation (Gao's LESO). Per axis i, e1 = eta - z1^,
//   z1^' = z2^ + gamma1 e1
//   z2^' = z3^ + F2 tau + F1^ + gamma2 e1          F2 = J M^-1
//   z3^' = gamma3 e1
// gamma1 = 3 w0, gamma2 = 3 w0^2, gamma3 = w0^3, so the error dynamics of one
// axis (with F1^ exact) have the characteristic polynomial (s + w0)^3.
// F1^, tau_d^ = M J^T z3^ (or the paper's J^-1 M z3^) and
// tau_d^' = M (J'^T z3^ + J^T z3^') are those of the NESO (observers/eso_common.hpp).
#pragma once

#include <string>

#include "observers/eso_common.hpp"
#include "observers/observer.hpp"

namespace usv {

struct LesoParams {
  // Default bandwidth 3 rad/s per axis: gamma = (9, 27, 27), comparable to the
  // section 4.1 NESO gamma1 = 10 and about 6x faster than the fastest
  // component (0.5 rad/s) of the paper's disturbances (eq. 49, 50). Low-frequency
  // estimation error of z3^ for a sinusoid of frequency w: about 3 w / w0
  // relative (the error transfer is s (s^2 + 3 w0 s + 3 w0^2) / (s + w0)^3).
  Vec3 omega0{3, 3, 3};  // rad/s
  std::string init = "measured";              // as neso: z2^(0) = J nu(0) or 0 ("zero")
  std::string tau_d_hat_form = "corrected";   // as neso: M J^T z3^ or "paper" J^-1 M z3^

  template <class Self, class V>
  static void visit(Self& self, V& v) {
    v("omega0", self.omega0); v("init", self.init); v("tau_d_hat_form", self.tau_d_hat_form);
  }
  void validate(const std::string& path) const;
};

class Leso final : public Observer {
 public:
  Leso(const LesoParams& p, const VesselParams& nominal);
  int state_size() const override { return 9; }  // z1^, z2^, z3^
  void init_state(const VesselState& x0, double* xo) const override;
  void evaluate(double t, const VesselState& x, const double* xo, DisturbanceEstimate& est,
                double* xo_dot) const override;
  void add_input(const VesselState& x, const Vec3& tau, const double* xo, double* xo_dot) const override;
  bool state_estimate(const VesselState& x, const double* xo, Vec3& eta_hat, Vec3& nu_hat) const override;
  json to_json() const override;

 private:
  LesoParams p_;
  eso::Model m_;
  bool paper_form_;
  Vec3 g1_, g2_, g3_;  // 3 w0, 3 w0^2, w0^3
};

}  // namespace usv
