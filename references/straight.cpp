// Straight line x_d = x0 + a t, y_d = y0 + b t (section 4.1: x_d = 10 t, y_d = t).
#include "references/straight.hpp"

#include <utility>

namespace usv {

// The position over [0, t_final] is checked with the scenario (experiments/sim/scenario.cpp).
void StraightParams::validate(const std::string& path) const {
  for (const auto& [key, v] : {std::pair{"x0", x0}, std::pair{"y0", y0}, std::pair{"a", a}, std::pair{"b", b}})
    require_reference_value(path, key, v);
}

RefPoint StraightReference::eval(double t) const {
  RefPoint r;
  r.xd = p_.x0 + p_.a * t;
  r.yd = p_.y0 + p_.b * t;
  r.xd1 = p_.a;
  r.yd1 = p_.b;
  return r;
}

json StraightReference::to_json() const {
  json j = write_params(p_);
  j["type"] = "straight";
  return j;
}

}  // namespace usv
