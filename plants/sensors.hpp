// Sensor noise (section "sensors", docs/mathematics.md section 1.3): the
// controller and the observer see the measurement y = x + n, the plant and the
// metrics the true state x. n is additive zero-mean Gaussian noise on the
// position (x, y; position_std per axis), the heading (heading_std), the body
// velocities (u, v; velocity_std) and the yaw rate (rate_std), held over each
// sample period T_s (zero-order hold): on [k T_s, (k+1) T_s) the noise is n_k.
//
// n_k is a pure function of (seed, k): six standard normals, in the order
// x, y, psi, u, v, r, from the stream derive_seed(seed, "sensors", k)
// (core/random.hpp), scaled by the standard deviations. All six are drawn
// whatever the deviations, so a change of one deviation leaves the others'
// realisations as they were. Same seed, same bits at any thread or rank count.
//
// sample_period null: simulation.control_period when sampled-data control is
// on (one measurement per control instant), else simulation.dt (a new sample
// every integration step). In the continuous-time loop the true state is read
// at every stage and the noise held; in the sampled-data loop the controller
// reads the state at its instants only, so the whole measurement is held.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

#include "core/params.hpp"
#include "core/types.hpp"

namespace usv {

struct SensorParams {
  double position_std = 0;              // m, per axis
  double heading_std = 0;               // rad
  double velocity_std = 0;              // m/s, u and v
  double rate_std = 0;                  // rad/s
  std::optional<double> sample_period;  // s; null: control_period if > 0, else dt
  template <class Self, class V>
  static void visit(Self& self, V& v) {
    v("position_std", self.position_std); v("heading_std", self.heading_std);
    v("velocity_std", self.velocity_std); v("rate_std", self.rate_std);
    v("sample_period", self.sample_period);
  }
  void validate(const std::string& path) const;
  bool on() const { return position_std > 0 || heading_std > 0 || velocity_std > 0 || rate_std > 0; }
};

class SensorNoise {
 public:
  SensorNoise() = default;
  // `sample_period` is the resolved T_s (> 0).
  SensorNoise(const SensorParams& p, std::uint64_t seed, double sample_period);
  bool on() const { return on_; }
  double sample_period() const { return ts_; }
  // The sample holding time t: floor(t / T_s), a time within 1e-6 periods
  // below a sample instant counted to it (t = n dt is n dt only to rounding).
  long sample_index(double t) const { return static_cast<long>(std::floor(t * inv_ts_ + 1e-6)); }
  // n_k as [x, y, psi] and [u, v, r].
  VesselState noise(long k) const;

 private:
  SensorParams p_;
  std::uint64_t seed_ = 0;
  double ts_ = 1, inv_ts_ = 1;
  bool on_ = false;
};

// The measurement y = x + n.
inline VesselState measured(const VesselState& x, const VesselState& n) {
  return VesselState(x.eta + n.eta, x.nu + n.nu);  // with cos, sin of the measured heading
}

}  // namespace usv
