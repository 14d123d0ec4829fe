#pragma once

#include "references/reference.hpp"

namespace usv {

struct StraightParams {
  double x0 = 0.0, y0 = 0.0;  // m
  double a = 10.0, b = 1.0;   // m/s (section 4.1)
  template <class Self, class V>
  static void visit(Self& self, V& v) { v("x0", self.x0); v("y0", self.y0); v("a", self.a); v("b", self.b); }
  void validate(const std::string& path) const;
};

class StraightReference final : public Reference {
 public:
  explicit StraightReference(const StraightParams& p) : p_(p) {}
  RefPoint eval(double t) const override;
  json to_json() const override;

 private:
  StraightParams p_;
};

}  // namespace usv
