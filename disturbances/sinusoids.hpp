#pragma once

#include <array>
#include <string>
#include <vector>

#include "disturbances/disturbance.hpp"

namespace usv {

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

 private:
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

class NoDisturbance final : public Disturbance {
 public:
  Vec3 eval(double) const override { return Vec3::Zero(); }
  Vec3 rate(double) const override { return Vec3::Zero(); }
  json to_json() const override { return json{{"type", "none"}}; }
};

}  // namespace usv
