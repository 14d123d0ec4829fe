#include "plants/vessel.hpp"

namespace usv {

namespace {
// A plausibility bound on the mass, inertia and damping coefficients (SI units):
// a 500 000 t tanker's yaw inertia is about 3e12 kg m^2, so 1e15 is a typo or a
// hostile value (1e308 would overflow m * u * v at the first step).
constexpr double kMaxVesselCoefficient = 1e15;
// And below: a model boat's surge mass is a few kg; 1e-6 (SI) is far below any
// vessel, and keeps 1/m, which the plant and the observers multiply by, finite
// (m = 5e-324 would make it inf and 0 * (1/m) NaN).
constexpr double kMinVesselCoefficient = 1e-6;

void require_coefficient(const std::string& path, const char* key, double v) {
  require_positive(path, key, v);
  if (v < kMinVesselCoefficient)
    fail_key(path, key, "must be >= 1e-6 (got " + format_number(v) + "), below any vessel");
  if (v > kMaxVesselCoefficient)
    fail_key(path, key, "must be <= 1e15 (got " + format_number(v) + "), beyond any vessel");
}
}  // namespace

void VesselParams::validate(const std::string& path) const {
  require_coefficient(path, "m11", m11);
  require_coefficient(path, "m22", m22);
  require_coefficient(path, "m33", m33);
  require_coefficient(path, "d11", d11);
  require_coefficient(path, "d22", d22);
  require_coefficient(path, "d33", d33);
  if (tau_u_max) require_positive(path, "tau_u_max", *tau_u_max);
  if (tau_r_max) require_positive(path, "tau_r_max", *tau_r_max);
  require_nonnegative(path, "tau_u_rate_max", tau_u_rate_max);
  require_nonnegative(path, "tau_r_rate_max", tau_r_rate_max);
  require_nonnegative(path, "actuator_time_constant", actuator_time_constant);
}

}  // namespace usv
