// "random_sinusoids": the paper's eq. 49 / 50 disturbance with random terms.
//
// Per channel c in {tau_du, tau_dv, tau_dr}:
//
//     tau_dc(t)  = bias_c + sum_{k=1..K_c} A_ck sin(omega_ck t + phi_ck)
//     tau_dc'(t) =          sum_{k=1..K_c} A_ck omega_ck cos(omega_ck t + phi_ck)
//
// with, independently for every term,
//     A_ck     ~ U[amplitude[0], amplitude[1])
//     omega_ck ~ U[omega[0], omega[1])        rad/s
//     phi_ck   ~ U[0, 2 pi)                  rad   (so sin covers the paper's cos terms too)
//
// Source: the structure is the paper's eq. 49/50 (sums of sin and cos of
// fixed frequencies); randomising amplitude, frequency and phase is the usual
// "random-phase sum of sinusoids" Monte Carlo disturbance. Nothing here claims
// to model the sea: it is a family of eq. 50-like signals.
//
// Draws: fixed at construction from DisturbanceContext::seed, channel c using
// its own SplitMix64 stream derive_seed(seed, "random_sinusoids", c) (core/random.hpp);
// term k takes the 3k-th..(3k+2)-th uniforms (amplitude, omega, phase), so the first
// terms do not change when count grows. to_json() writes the parameters, not
// the draws: scenario.json + simulation.seed repeat the run exactly.
//
// Defaults bracket eq. 50 (Section 4.2): K = 2 per channel,
//     tau_du: A in [0.5e5, 1.5e5) N,   omega in [0.1, 0.6) rad/s
//     tau_dv: A in [0.5e4, 1.5e4) N,   omega in [0.05, 0.5) rad/s
//     tau_dr: A in [0.5e6, 1.5e6) N m, omega in [0.2, 0.6) rad/s
// bias 0. Scenario keys (each channel optional):
//   {"type": "random_sinusoids",
//    "tau_du": {"count": 2, "amplitude": [5e4, 1.5e5], "omega": [0.1, 0.6], "bias": 0}, ...}
#pragma once

#include <array>
#include <string>
#include <vector>

#include "disturbances/disturbance.hpp"
#include "disturbances/sinusoids.hpp"

namespace usv {

struct RandomSinusoidChannelParams {
  int count = 2;                       // K, number of terms (0 allowed: bias only)
  std::vector<double> amplitude{1, 1};  // [min, max) of the term amplitude (N or N m), min >= 0
  std::vector<double> omega{0.1, 0.5};  // [min, max) of the angular frequency, rad/s, min >= 0
  double bias = 0.0;                   // constant offset (N or N m)
  template <class Self, class V>
  static void visit(Self& self, V& v) {
    v("count", self.count);
    v("amplitude", self.amplitude);
    v("omega", self.omega);
    v("bias", self.bias);
  }
  void validate(const std::string& path) const;
};

struct RandomSinusoidsParams {
  std::array<RandomSinusoidChannelParams, 3> channel;  // tau_du, tau_dv, tau_dr
  RandomSinusoidsParams();                             // the eq. 50-like defaults above
};

class RandomSinusoidsDisturbance final : public Disturbance {
 public:
  RandomSinusoidsDisturbance(const RandomSinusoidsParams& p, std::uint64_t seed);
  static std::unique_ptr<Disturbance> from_json(const json& j, const std::string& path,
                                                const DisturbanceContext& ctx);
  Vec3 eval(double t) const override;
  Vec3 rate(double t) const override;
  json to_json() const override;

  const RandomSinusoidsParams& params() const { return p_; }
  // The drawn terms of channel c (sine terms: amplitude, omega, phase).
  const std::vector<SinusoidTerm>& terms(int c) const { return ch_[c].terms; }

 private:
  RandomSinusoidsParams p_;
  std::array<SinusoidChannel, 3> ch_;
};

}  // namespace usv
