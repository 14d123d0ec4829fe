#pragma once

#include "references/reference.hpp"

namespace usv {

// Lemniscate of Gerono: theta = w t + phase, w = 2 pi / period;
// x_d = cx + A sin(theta), y_d = cy + B sin(theta) cos(theta) = cy + (B/2) sin(2 theta).
// The defaults (A = B = 300 m, period 300 s) keep the smallest radius of
// curvature, B^2 / A at the tips, at the 300 m of the paper's circle, and the
// speed between w B = 6.3 m/s (tips) and w sqrt(A^2 + B^2) = 8.9 m/s (centre),
// below the 9-10 m/s of the paper's sections 4.1 and 4.2.
struct Figure8Params {
  double cx = 0.0, cy = 0.0;  // centre, m
  double A = 300.0;           // half-length along x, m
  double B = 300.0;           // y_d spans [cy - B/2, cy + B/2], m
  double period = 300.0;      // s
  double phase = 0.0;         // rad
  template <class Self, class V>
  static void visit(Self& self, V& v) {
    v("cx", self.cx); v("cy", self.cy); v("A", self.A); v("B", self.B); v("period", self.period);
    v("phase", self.phase);
  }
  void validate(const std::string& path) const;
};

class Figure8Reference final : public Reference {
 public:
  explicit Figure8Reference(const Figure8Params& p);
  RefPoint eval(double t) const override;
  json to_json() const override;

 private:
  Figure8Params p_;
  double w_;  // 2 pi / period
};

}  // namespace usv
