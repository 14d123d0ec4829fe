#pragma once

#include "references/reference.hpp"

namespace usv {

// theta = omega t + phase;  x_d = cx + direction R sin(theta),  y_d = cy + R cos(theta).
// direction = +1 is the paper's section 4.2 (x_d = 300 sin 0.03t, y_d = 300 cos 0.03t),
// direction = -1 runs the same circle the other way from the same start point.
struct CircleParams {
  double cx = 0.0, cy = 0.0;  // centre, m
  double radius = 300.0;      // m
  double omega = 0.03;        // rad/s
  double phase = 0.0;         // rad
  int direction = 1;          // +1 or -1
  template <class Self, class V>
  static void visit(Self& self, V& v) {
    v("cx", self.cx); v("cy", self.cy); v("radius", self.radius); v("omega", self.omega); v("phase", self.phase);
    v("direction", self.direction);
  }
  void validate(const std::string& path) const;
};

class CircleReference final : public Reference {
 public:
  explicit CircleReference(const CircleParams& p) : p_(p) {}
  RefPoint eval(double t) const override;
  json to_json() const override;

 private:
  CircleParams p_;
};

}  // namespace usv
