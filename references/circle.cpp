// Circular reference of section 4.2 with analytic derivatives up to the third.
#include "references/circle.hpp"

#include <cmath>

namespace usv {

void CircleParams::validate(const std::string& path) const {
  require_positive(path, "radius", radius);
  if (direction != 1 && direction != -1) fail_key(path, "direction", "must be +1 or -1");
  // The k-th derivative is at most R omega^k.
  require_reference_rates(path, "radius", radius, "omega", omega);
  require_reference_value(path, "cx", cx);
  require_reference_value(path, "cy", cy);
}

RefPoint CircleReference::eval(double t) const {
  const double th = p_.omega * t + p_.phase;
  const double s = std::sin(th), c = std::cos(th);
  const double R = p_.radius, w = p_.omega, d = p_.direction;
  RefPoint r;
  r.xd = p_.cx + d * R * s;
  r.yd = p_.cy + R * c;
  r.xd1 = d * R * w * c;
  r.yd1 = -R * w * s;
  r.xd2 = -d * R * w * w * s;
  r.yd2 = -R * w * w * c;
  r.xd3 = -d * R * w * w * w * c;
  r.yd3 = R * w * w * w * s;
  return r;
}

json CircleReference::to_json() const {
  json j = write_params(p_);
  j["type"] = "circle";
  return j;
}

}  // namespace usv
