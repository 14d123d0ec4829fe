#pragma once

#include <array>
#include <string>
#include <vector>

#include "disturbances/disturbance.hpp"

namespace usv {

// The JSON keys of the three body-frame channels, in the order of tau_d.
inline constexpr const char* kSinusoidChannels[3] = {"tau_du", "tau_dv", "tau_dr"};

// One term amplitude * f(omega t + phase), f = sin or cos.
struct SinusoidTerm {
  double amplitude = 1.0;
  double omega = 0.0;  // rad/s
  double phase = 0.0;  // rad
  bool cosine = false;
};

// One channel: bias + scale * sum of terms. The paper's eq. 49 and eq. 50 are
// of this form with scale = 1e3, 1e2, ... and unit-amplitude terms, so the
// arithmetic is exactly the printed 1e3 (sin 0.2t + cos 0.5t).
struct SinusoidChannel {
  double scale = 1.0;
  double bias = 0.0;
  std::vector<SinusoidTerm> terms;
  double eval(double t) const;
  double rate(double t) const;
};

class SinusoidsDisturbance final : public Disturbance {
 public:
  explicit SinusoidsDisturbance(std::array<SinusoidChannel, 3> ch);
  static std::unique_ptr<Disturbance> from_json(const json& j, const std::string& path);
  Vec3 eval(double t) const override;
  Vec3 rate(double t) const override;
  json to_json() const override;
  // SinusoidsGridEvaluator below (nullptr beyond the flat arrays' capacity).
  std::unique_ptr<DisturbanceGridEvaluator> grid_evaluator(double step) const override;

 private:
  friend class SinusoidsGridEvaluator;
  // The channel sums from the per-angle values val[2 a] = sin, val[2 a + 1] = cos.
  Vec3 combine(const double* val) const;
  std::array<SinusoidChannel, 3> ch_;
  // eval(): the distinct angles omega t + phase over all terms (the paper's
  // eq. 49 has sin 0.5t in tau_dr and cos 0.5t in tau_du: one sincos for both),
  // each with the functions some term needs, and the terms of the three
  // channels in order, each reading one slot of the per-angle values
  // (2 angle + 0 for its sine, + 1 for its cosine). Built once, in flat
  // fixed-size arrays (no pointer chasing or size recomputation per call); up
  // to kMaxAngles angles and kMaxTerms terms, beyond which eval() falls back to
  // term by term.
  enum Need : int { kSinOnly, kCosOnly, kBoth };
  struct Angle {
    double omega = 0, phase = 0;
    Need need = kSinOnly;
  };
  struct TermRef {
    double amplitude = 0;
    int slot = 0;
  };
  static constexpr int kMaxAngles = 16, kMaxTerms = 32;
  bool flat_ = false;  // the terms fit the arrays below
  int n_angles_ = 0;
  std::array<Angle, kMaxAngles> angles_{};
  std::array<TermRef, kMaxTerms> terms_{};
  std::array<int, 4> term_begin_{};  // channel c: terms_[term_begin_[c], term_begin_[c + 1])
  std::array<double, 3> bias_{}, scale_{};
};

// Sinusoids on a fixed time grid: each distinct angle th = omega t + phase is
// advanced from the previous call's time by the angle addition
//   sin(th + omega h) = sin th cos(omega h) + cos th sin(omega h),
//   cos(th + omega h) = cos th cos(omega h) - sin th sin(omega h)
// (per angle 4 multiplications and 2 additions, which GCC may pair, instead of
// a glibc sincos, ~90 instructions) when the time is the next grid point
// t_a + (k + 1) h of the latest anchor t_a (within kTimeTol relative, a few ulp
// of t: RK4 forms its mid stage as n dt + dt/2, not as t_a + (k + 1) h); any
// other time, and every kReanchor-th grid step, is an anchor: sin and cos
// evaluated directly (glibc). The channels are bias + sum_k (scale amplitude_k)
// f_k, the products folded at construction. Error against eval(t), per unit of
// a channel's scale sum_k |amplitude_k| (derivation in tests/sinusoids_test.cpp):
// below 1e-12 for |omega h| <= 1 and |t| <= 200 (grows with t through the time
// tolerance: < 1e-11 for t <= 1e4), a few ulp at anchors.
class SinusoidsGridEvaluator final : public DisturbanceGridEvaluator {
 public:
  static constexpr int kReanchor = 1024;        // grid steps between direct evaluations
  static constexpr double kTimeTol = 16 * 2.220446049250313e-16;  // |t - t_grid| <= kTimeTol (|t| + h)
  SinusoidsGridEvaluator(const SinusoidsDisturbance& d, double step);
  Vec3 eval(double t) override;
  long anchors() const { return anchors_; }  // direct evaluations so far
  long advances() const { return advances_; }  // recurrence steps so far

 private:
  static constexpr int kMaxAngles = SinusoidsDisturbance::kMaxAngles, kMaxTerms = SinusoidsDisturbance::kMaxTerms;
  [[gnu::noinline]] void anchor(double t);  // out of line: eval()'s recurrence path saves no registers
  const SinusoidsDisturbance& d_;
  double h_;
  double ta_ = 0.0;  // the latest anchor time
  int k_ = kReanchor;  // grid steps since the anchor (kReanchor: none yet)
  int n_angles_ = 0, n_terms_ = 0;
  long anchors_ = 0, advances_ = 0;
  // Per angle a: val_ = [sin, cos] at ta_ + k_ h; rc_ = [cos, cos] and
  // rs_ = [sin, -sin] of omega h, so that val <- val rc_ + swap(val) rs_.
  alignas(16) double val_[2 * kMaxAngles] = {};
  alignas(16) double rc_[2 * kMaxAngles] = {};
  alignas(16) double rs_[2 * kMaxAngles] = {};
  struct Term {
    double weight;  // scale of its channel x amplitude
    int slot;       // into val_
    int channel;
  };
  Term terms_[kMaxTerms] = {};
  double bias_[3] = {};
};

// Defined in sinusoids.cpp (hot), not here: the registry that constructs it is cold code.
class NoDisturbance final : public Disturbance {
 public:
  Vec3 eval(double) const override;
  Vec3 rate(double) const override;
  json to_json() const override;
};

}  // namespace usv
