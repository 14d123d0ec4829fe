// los_pid: a practitioner's baseline that is not on the paper's virtual law.
// Line-of-sight guidance (Fossen, Handbook of Marine Craft Hydrodynamics and
// Motion Control, 2nd ed., ch. 12: lookahead-based LOS steering) along the
// direction of the reference's motion, a surge PI and a heading PID.
//
//   chi_p = atan2(yd', xd')                        path-tangential angle
//   s = cos chi_p (xd - x) + sin chi_p (yd - y)    along-track error (> 0: behind)
//   e = -sin chi_p (x - xd) + cos chi_p (y - yd)   cross-track error
//   psi_d = chi_p - atan(e / Delta)                LOS heading, lookahead Delta
//   u_d = clamp(U + k_s s, 0, u_max), U = |(xd', yd')|
//   tau_u = d11 u_d + m11 (kp_u (u_d - u) + ki_u z_u),      z_u' = u_d - u
//   tau_r = d33 r + m33 (kp_psi e_psi + ki_psi z_psi - kd_psi r),  z_psi' = e_psi
// with e_psi = psi_d - psi wrapped to (-pi, pi] and the nominal model's
// m11, d11, m33, d33 (ControllerContext::nominal). Its two states are the
// integrals z_u, z_psi. Its diagnostic channels: u_d, e_u = u_d - u (surge
// error), e_ct (cross-track error), psi_d, e_psi; e_ct and e_psi are its
// divergence quantities. It declares no ue/ve (velocity errors of the paper's
// virtual law), so its iae_ue, iae_ve and settling_time_velocity are null.
#pragma once

#include <string>

#include "controllers/controller.hpp"

namespace los_pid {

struct Params {
  double lookahead = 40.0;  // Delta, m
  double k_s = 0.1;         // along-track speed gain, 1/s
  double u_max = 20.0;      // m/s
  double kp_u = 0.5;        // 1/s
  double ki_u = 0.05;       // 1/s^2
  double kp_psi = 1.0;      // 1/s^2 (natural frequency 1 rad/s)
  double kd_psi = 2.0;      // 1/s (damping ratio 1)
  double ki_psi = 0.01;     // 1/s^3

  template <class Self, class V>
  static void visit(Self& self, V& v) {
    v("lookahead", self.lookahead); v("k_s", self.k_s); v("u_max", self.u_max);
    v("kp_u", self.kp_u); v("ki_u", self.ki_u);
    v("kp_psi", self.kp_psi); v("kd_psi", self.kd_psi); v("ki_psi", self.ki_psi);
  }
  void validate(const std::string& path) const;
};

class LosPid final : public usv::Controller {
 public:
  LosPid(const Params& p, const usv::ControllerContext& ctx) : p_(p), m_(ctx.nominal) {}
  int state_size() const override { return 2; }
  void init_state(const usv::VesselState&, const usv::RefPoint&, double* xc) const override {
    xc[0] = xc[1] = 0.0;
  }
  usv::Vec3 compute(double t, const usv::VesselState& x, const usv::RefPoint& ref, const usv::DisturbanceEstimate& d_hat,
                    const double* xc, double* xc_dot, usv::ControlDiagnostics& diag) const override;
  usv::json to_json() const override;
  std::vector<std::string> diagnostic_channels() const override { return {"u_d", "e_u", "e_ct", "psi_d", "e_psi"}; }
  std::vector<std::string> divergence_quantities() const override { return {"e_ct", "e_psi"}; }

 private:
  Params p_;
  usv::VesselParams m_;
};

// The factory of the registries: reads and validates the section (unknown keys refused).
std::unique_ptr<usv::Controller> make(const usv::json& section, const std::string& path,
                                      const usv::ControllerContext& ctx);

inline constexpr const char* kName = "los_pid";
inline constexpr const char* kDescription = "example: surge PI + heading PID on LOS guidance (Fossen ch. 12)";

}  // namespace los_pid
