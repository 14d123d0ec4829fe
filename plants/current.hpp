// Ocean current (section "current", docs/mathematics.md section 1.2): the
// water's velocity in the earth frame, V_e(t) = V_c(t) [cos beta_c(t), sin beta_c(t)],
// irrotational (uniform in space), with V_c the speed and beta_c the direction
// the water flows towards.
//
//   "none"          no current (default)
//   "constant"      V_c = speed, beta_c = direction
//   "gauss_markov"  V_c and beta_c are first-order Gauss-Markov processes with
//                   means speed, direction, standard deviations speed_std,
//                   direction_std and time constants speed_time_constant,
//                   direction_time_constant (Fossen, Handbook of Marine Craft
//                   Hydrodynamics and Motion Control, 2011, the ocean current
//                   model: slowly varying speed and direction as first-order
//                   Gauss-Markov processes). Realised like the gauss_markov
//                   disturbance (disturbances/gauss_markov.hpp): exact
//                   discretisation on the grid t_k = k h, cubic Hermite (C1)
//                   interpolation between grid points, so V_e is a
//                   deterministic function of (t, seed) and has a continuous
//                   derivative; the streams are derive_seed(seed, "current", 0)
//                   for the speed and 1 for the direction. A drawn speed below
//                   zero is water flowing the other way.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/params.hpp"
#include "core/types.hpp"
#include "plants/vessel.hpp"

namespace usv {

struct CurrentParams {
  std::string type = "none";            // "none" | "constant" | "gauss_markov"
  double speed = 0;                     // m/s, V_c (gauss_markov: its mean)
  double direction = 0;                 // rad, beta_c (gauss_markov: its mean)
  double speed_std = 0.05;              // m/s, gauss_markov
  double direction_std = 0.1;           // rad, gauss_markov
  double speed_time_constant = 300;     // s, gauss_markov
  double direction_time_constant = 300; // s, gauss_markov
  double h = 1.0;                       // s, gauss_markov grid step
  std::optional<double> horizon;        // s, gauss_markov; null: simulation.t_final
  // The keys of the section's type only: a key of another type is unknown.
  template <class Self, class V>
  static void visit(Self& self, V& v) {
    if (self.type == "none") return;
    v("speed", self.speed); v("direction", self.direction);
    if (self.type != "gauss_markov") return;
    v("speed_std", self.speed_std); v("direction_std", self.direction_std);
    v("speed_time_constant", self.speed_time_constant);
    v("direction_time_constant", self.direction_time_constant);
    v("h", self.h); v("horizon", self.horizon);
  }
  void validate(const std::string& path) const;
};

// Reads the section (absent: "none"); InputError naming the key on bad input.
CurrentParams read_current(const json& section, const std::string& path);
json write_current(const CurrentParams& p);

// A scalar first-order Gauss-Markov process on a grid, interpolated C1 (the
// realisation of disturbances/gauss_markov.hpp for one channel).
class GaussMarkovSignal {
 public:
  GaussMarkovSignal() = default;
  GaussMarkovSignal(double mean, double sd, double T, double h, double horizon, std::uint64_t stream_seed);
  double value(double t) const;
  double rate(double t) const;
  double grid_value(long k) const { return x_[static_cast<std::size_t>(k)]; }
  long grid_size() const { return static_cast<long>(x_.size()); }

 private:
  double h_ = 1, t_end_ = 0;
  std::vector<double> x_, m_;  // grid values, Hermite slopes
};

// The current of one run: immutable, shared by every thread.
class Current {
 public:
  static constexpr long kMaxGridPoints = 20'000'000;
  Current() = default;
  // `horizon` is used when p.horizon is null (simulation.t_final).
  Current(const CurrentParams& p, std::uint64_t seed, double horizon, const std::string& path = "current");
  bool on() const { return on_; }
  const CurrentParams& params() const { return p_; }
  // V_e = [Vx, Vy] (m/s, earth frame) at t and its time derivative.
  void eval(double t, double v[2], double v_dot[2]) const;

 private:
  CurrentParams p_;
  bool on_ = false, varying_ = false;
  double vx_ = 0, vy_ = 0;  // constant: V_e
  GaussMarkovSignal speed_, direction_;
};

// The vessel in the current (docs/mathematics.md section 1.2; Fossen 2011, the
// equations of motion in a current, diagonal model, irrotational current): the
// hydrodynamics act on the velocity relative to the water,
//   nu_c = R(psi)^T [Vx, Vy, 0]^T,   nu_r = nu - nu_c,
//   M nu_r' + C(nu_r) nu_r + D nu_r = tau + tau_d,
//   eta' = J(psi) nu                      (the absolute velocity),
// with the state (eta, nu) absolute as without current, so
//   nu' = nu_r' + nu_c',   nu_c' = [r v_c, -r u_c, 0]^T + R(psi)^T [Vx', Vy', 0]^T.
// c, s: cos psi, sin psi. With V = V' = 0 it is eq. 3.
inline void derivative_in_current(const VesselParams& p, double c, double s, const VesselState& x, const Vec3& tau,
                                  const Vec3& tau_d, const double V[2], const double V_dot[2], Vec3& eta_dot,
                                  Vec3& nu_dot) {
  const double u = x.nu[0], v = x.nu[1], r = x.nu[2];
  eta_dot[0] = u * c - v * s;
  eta_dot[1] = u * s + v * c;
  eta_dot[2] = r;
  const double uc = c * V[0] + s * V[1], vc = -s * V[0] + c * V[1];
  const double ur = u - uc, vr = v - vc;
  nu_dot[0] = (p.m22 * vr * r - p.d11 * ur + tau_d[0] + tau[0]) / p.m11 + (r * vc + c * V_dot[0] + s * V_dot[1]);
  nu_dot[1] = (-p.m11 * ur * r - p.d22 * vr + tau_d[1]) / p.m22 + (-r * uc - s * V_dot[0] + c * V_dot[1]);
  nu_dot[2] = ((p.m11 - p.m22) * ur * vr - p.d33 * r + tau_d[2] + tau[2]) / p.m33;
}

}  // namespace usv
