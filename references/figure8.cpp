// Figure-eight (lemniscate of Gerono) with analytic derivatives up to the third
// (docs/mathematics.md, section "Figure-eight and waypoint references").
#include "references/figure8.hpp"

#include <cmath>

namespace usv {

namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

// The reader has checked that every number is finite.
void Figure8Params::validate(const std::string& path) const {
  require_positive(path, "A", A);
  require_positive(path, "B", B);
  require_positive(path, "period", period);
  // x = cx + A sin, y = cy + B/2 sin 2: the k-th derivative is at most A w^k, 2^k B w^k / 2.
  const double w = 2.0 * kPi / period;
  require_reference_rates(path, "A", A, "period", w);
  require_reference_rates(path, "B", B, "period", 2 * w);
  require_reference_value(path, "cx", cx);
  require_reference_value(path, "cy", cy);
}

Figure8Reference::Figure8Reference(const Figure8Params& p) : p_(p), w_(2.0 * kPi / p.period) {}

RefPoint Figure8Reference::eval(double t) const {
  const double th = w_ * t + p_.phase;
  const double s = std::sin(th), c = std::cos(th);
  // sin 2theta and cos 2theta from the same sin, cos: one sincos per call.
  const double s2 = 2.0 * s * c, c2 = c * c - s * s;
  const double A = p_.A, B = p_.B, w = w_, ww = w * w, www = ww * w;
  RefPoint r;
  r.xd = p_.cx + A * s;
  r.yd = p_.cy + 0.5 * B * s2;
  r.xd1 = A * w * c;
  r.yd1 = B * w * c2;
  r.xd2 = -A * ww * s;
  r.yd2 = -2.0 * B * ww * s2;
  r.xd3 = -A * www * c;
  r.yd3 = -4.0 * B * www * c2;
  return r;
}

json Figure8Reference::to_json() const {
  json j = write_params(p_);
  j["type"] = "figure8";
  return j;
}

}  // namespace usv
