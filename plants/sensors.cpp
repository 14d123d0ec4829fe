// Sensor noise: model and streams in sensors.hpp.
#include "plants/sensors.hpp"

#include "core/random.hpp"

namespace usv {

void SensorParams::validate(const std::string& path) const {
  require_nonnegative(path, "position_std", position_std);
  require_nonnegative(path, "heading_std", heading_std);
  require_nonnegative(path, "velocity_std", velocity_std);
  require_nonnegative(path, "rate_std", rate_std);
  if (sample_period) require_positive(path, "sample_period", *sample_period);
}

SensorNoise::SensorNoise(const SensorParams& p, std::uint64_t seed, double sample_period)
    : p_(p), seed_(seed), ts_(sample_period), inv_ts_(1.0 / sample_period), on_(p.on()) {}

VesselState SensorNoise::noise(long k) const {
  rng::Rng gen(seed_, "sensors", static_cast<std::uint64_t>(k));
  VesselState n;
  n.eta[0] = p_.position_std * gen.normal();
  n.eta[1] = p_.position_std * gen.normal();
  n.eta[2] = p_.heading_std * gen.normal();
  n.nu[0] = p_.velocity_std * gen.normal();
  n.nu[1] = p_.velocity_std * gen.normal();
  n.nu[2] = p_.rate_std * gen.normal();
  return n;
}

}  // namespace usv
