// Actuator dynamics between the commanded input tau_c and the applied input
// tau_a (docs/mathematics.md section 1.1; the first-order actuator model with
// saturation of Fossen's MSS toolbox and PythonVehicleSimulator): per actuated
// channel (surge force, yaw moment),
//
//     y = sat(tau_c, tau_max)                                  magnitude limit
//     tau_a' = clip((y - tau_a) / T, -R, R)                    lag T, rate limit R
//
// The target y lies within the magnitude limit, so an applied input that starts
// inside stays inside (it moves towards y). A channel without a rate limit
// (R = 0 in the file: none) and without a lag (T = 0) applies y at once. A
// channel with a rate limit and T = 0 is a pure rate limiter: its exact form
// (advance) moves at the rate R until it reaches y; its continuous form uses
// the lag `min_lag` (the integration step, given by the closed loop), the
// fastest lag an explicit integrator with that step resolves, so that the
// right-hand side stays Lipschitz.
//
// Two forms: derivative() for the continuous-time loop, where tau_a is a state
// integrated with the vessel; advance() for the sampled-data loop, where tau_c
// is held over a period and the solution under the held command is exact:
// with e = y - a, while |e| > R T the rate is R sign(e) (a straight line),
// afterwards the lag's exponential e(t) = e1 exp(-t/T).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/types.hpp"
#include "plants/vessel.hpp"

namespace usv {

class Actuator {
 public:
  // Channel 0 = surge force (tau[0]), channel 1 = yaw moment (tau[2]).
  static constexpr int kStates = 2;

  Actuator(const VesselParams& p, double min_lag) {
    const double inf = std::numeric_limits<double>::infinity();
    ch_[0] = Channel{p.tau_u_max ? *p.tau_u_max : inf, p.tau_u_rate_max > 0 ? p.tau_u_rate_max : inf,
                     p.actuator_time_constant};
    ch_[1] = Channel{p.tau_r_max ? *p.tau_r_max : inf, p.tau_r_rate_max > 0 ? p.tau_r_rate_max : inf,
                     p.actuator_time_constant};
    for (Channel& c : ch_) {
      c.dynamic = c.T > 0 || c.R < inf;
      c.T_cont = c.T > 0 ? c.T : min_lag;
    }
    on_ = ch_[0].dynamic || ch_[1].dynamic;
  }
  // Whether the applied input is a state (otherwise applied() is the target).
  bool on() const { return on_; }
  // Whether channel i has dynamics (a lag or a rate limit).
  bool dynamic(int i) const { return ch_[i].dynamic; }

  // The magnitude-clipped target of channel i.
  double target(int i, const Vec3& tau_c) const {
    const double m = ch_[i].max;
    return std::clamp(tau_c[i == 0 ? 0 : 2], -m, m);
  }
  // The applied input: the state a of a dynamic channel, else the target; no sway actuator.
  Vec3 applied(const Vec3& tau_c, const double* a) const {
    return Vec3(ch_[0].dynamic ? a[0] : target(0, tau_c), 0.0, ch_[1].dynamic ? a[1] : target(1, tau_c));
  }
  // Continuous form: a' (0 for a channel without dynamics).
  void derivative(const Vec3& tau_c, const double* a, double* a_dot) const {
    for (int i = 0; i < kStates; ++i) {
      const Channel& c = ch_[i];
      a_dot[i] = c.dynamic ? std::clamp((target(i, tau_c) - a[i]) / c.T_cont, -c.R, c.R) : 0.0;
    }
  }
  // Whether a dynamic channel's rate is at its limit (the continuous form's clip is active).
  bool rate_limited(const Vec3& tau_c, const double* a) const {
    for (int i = 0; i < kStates; ++i) {
      const Channel& c = ch_[i];
      if (c.dynamic && c.R < std::numeric_limits<double>::infinity() &&
          std::fabs(target(i, tau_c) - a[i]) > c.R * c.T_cont)
        return true;
    }
    return false;
  }
  // Exact form: the state after h >= 0 s of the held command tau_c, from a.
  void advance(const Vec3& tau_c, const double* a, double h, double* out) const {
    for (int i = 0; i < kStates; ++i) out[i] = advance_channel(i, target(i, tau_c), a[i], h);
  }
  // The starting state: the target of the initial command (at rest: 0).
  void init_state(const Vec3& tau_c, double* a) const {
    for (int i = 0; i < kStates; ++i) a[i] = ch_[i].dynamic ? target(i, tau_c) : 0.0;
  }

 private:
  struct Channel {
    double max, R, T;
    bool dynamic = false;
    double T_cont = 0;  // the lag of the continuous form
  };
  double advance_channel(int i, double y, double a, double h) const {
    const Channel& c = ch_[i];
    if (!c.dynamic) return y;
    const double e = y - a, mag = std::fabs(e), sgn = e < 0 ? -1.0 : 1.0;
    const double band = c.R * c.T;  // |e| up to which the lag is not rate limited (inf without a rate limit)
    if (c.T > 0 && mag <= band)
      return a + e * -std::expm1(-h / c.T);
    // Rate limited: the straight line for t1 = (|e| - R T) / R, then the lag (or, T = 0, stop at y).
    const double t1 = (mag - band) / c.R;
    if (h <= t1) return a + sgn * c.R * h;
    if (c.T == 0) return y;
    return y - sgn * band * std::exp(-(h - t1) / c.T);
  }
  Channel ch_[kStates];
  bool on_ = false;
};

}  // namespace usv
