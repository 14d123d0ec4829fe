// "gauss_markov": first-order Gauss-Markov (Ornstein-Uhlenbeck) force per channel.
//
// Model (per channel, time constant T > 0, stationary mean mu, stationary std sigma):
//
//     dx = -(x - mu)/T dt + sigma sqrt(2/T) dW
//
// the standard slowly-varying "bias" model of environmental loads (Fossen,
// Handbook of Marine Craft Hydrodynamics and Motion Control, 2011, sec. 10.1 /
// 11.3.1 "first-order Markov process"; Brown & Hwang, Introduction to Random
// Signals and Applied Kalman Filtering, sec. 2.9: autocorrelation
// R(tau) = sigma^2 e^{-|tau|/T}).
//
// Realisation: exact discretisation on the fixed grid t_k = k h (no
// discretisation error in the grid values: they are samples of the continuous
// process),
//
//     x_0     = mu + sigma w_0                       ("start": "stationary", default)
//               mu                                   ("start": "mean")
//     x_{k+1} = mu + phi (x_k - mu) + sigma sqrt(1 - phi^2) w_{k+1},   phi = e^{-h/T}
//
// w_k i.i.d. standard normal from channel c's SplitMix64 stream
// derive_seed(seed, "gauss_markov", c) (core/random.hpp). The sequence is
// generated forward, so x_k does not depend on the horizon, and neither does
// the interpolated signal on [0, horizon]: a longer horizon extends the same
// realisation.
//
// Between grid points: cubic Hermite interpolation with Catmull-Rom slopes
//     m_k = (x_{k+1} - x_{k-1}) / (2h)  (interior),   m_0 = m_n = 0  (ends),
// which is C1: eval(t) is continuous and rate(t) (the exact derivative of the
// interpolant) is continuous too, including at grid points. It passes through
// the grid values exactly. (The OU path itself is nowhere differentiable; the
// interpolant is a C1 smoothing on the scale h, and its variance between grid
// points differs from sigma^2 by O(h/T), i.e. < 1 % for the defaults.)
//
// Horizon: the grid covers [0, H] with H = "horizon" if given, else
// DisturbanceContext::horizon (simulation.t_final, when the scenario builder
// sets it), else 3600 s. The grid ends at t_end = the first grid point after
// H plus one more step (t_end in [H + h, H + 2h)); outside [0, t_end] the signal is
// held constant at the end value (rate 0), which is continuous and C1 because
// the end slopes are 0. Memory: 2 * 3 * (H/h + 3) doubles.
//
// Defaults (of the order of eq. 50): T = [10, 10, 10] s, sigma = [1e5, 1e4, 1e6]
// (N, N, N m; eq. 50's RMS per channel), mu = 0, h = 0.1 s, start "stationary".
//   {"type": "gauss_markov", "T": [10,10,10], "sigma": [1e5,1e4,1e6], "mu": [0,0,0],
//    "h": 0.1, "horizon": null, "start": "stationary"}
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "disturbances/disturbance.hpp"

namespace usv {

struct GaussMarkovParams {
  Vec3 T{10.0, 10.0, 10.0};       // s, time constants (> 0)
  Vec3 sigma{1e5, 1e4, 1e6};      // stationary standard deviation (>= 0): N, N, N m
  Vec3 mu{0.0, 0.0, 0.0};         // stationary mean: N, N, N m
  double h = 0.1;                 // s, grid step (> 0)
  std::optional<double> horizon;  // s; null: DisturbanceContext::horizon, else 3600
  std::string start = "stationary";  // "stationary" | "mean"
  template <class Self, class V>
  static void visit(Self& self, V& v) {
    v("T", self.T);
    v("sigma", self.sigma);
    v("mu", self.mu);
    v("h", self.h);
    v("horizon", self.horizon);
    v("start", self.start);
  }
  void validate(const std::string& path) const;
};

class GaussMarkovDisturbance final : public Disturbance {
 public:
  static constexpr double kDefaultHorizon = 3600.0;  // s
  static constexpr long kMaxGridPoints = 20'000'000;

  // `context_horizon` is used when p.horizon is null (<= 0: kDefaultHorizon).
  // `path` prefixes the InputError of the grid-size check.
  GaussMarkovDisturbance(const GaussMarkovParams& p, std::uint64_t seed, double context_horizon = 0.0,
                         const std::string& path = "disturbance");
  static std::unique_ptr<Disturbance> from_json(const json& j, const std::string& path,
                                                const DisturbanceContext& ctx);
  Vec3 eval(double t) const override;
  Vec3 rate(double t) const override;
  json to_json() const override;

  const GaussMarkovParams& params() const { return p_; }
  double horizon() const { return horizon_; }  // the grid covers [0, horizon() + h] at least
  long grid_size() const { return static_cast<long>(x_[0].size()); }
  // Grid value x_k of channel c (t_k = k h).
  double grid_value(int c, long k) const { return x_[c][static_cast<std::size_t>(k)]; }

 private:
  GaussMarkovParams p_;
  double horizon_ = 0;
  double t_end_ = 0;  // (n - 1) h, last grid time
  std::array<std::vector<double>, 3> x_;  // grid values
  std::array<std::vector<double>, 3> m_;  // Hermite slopes
};

}  // namespace usv
