// The sea physics in the closed loop (docs/mathematics.md sections 1.1-1.3):
// the actuator states appended to the closed-loop state, the current in the
// plant, the sensor noise between the true state and what the controller and
// the observer see. Each is off by default; off, the closed loop runs the
// plain eq. 3 path bit for bit (one predictable branch per feature and stage).
#pragma once

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/types.hpp"
#include "experiments/sim/scenario.hpp"
#include "plants/actuator.hpp"
#include "plants/current.hpp"
#include "plants/sensors.hpp"

namespace usv {

// What the sea physics read from time alone, kept with the time inputs of
// the latest distinct time (TimeInputs::sea): the current and its rate, and
// the sensor noise of sample noise_k (formed again only when the sample changes).
struct SeaInputs {
  double V[2] = {0, 0}, V_dot[2] = {0, 0};  // m/s, m/s^2, earth frame
  VesselState noise;
  long noise_k = -1;
};

class SeaLoop {
 public:
  explicit SeaLoop(const Scenario& s)
      : act_(s.vessel, s.sim.dt),
        sensors_(s.sensors, s.sim.seed, s.sensor_sample_period()),
        current_(s.current),
        current_on_(s.current && s.current->on()),
        na_(act_.on() ? Actuator::kStates : 0) {}

  bool actuator_on() const { return na_ > 0; }
  bool sensors_on() const { return sensors_.on(); }
  bool current_on() const { return current_on_; }
  int actuator_states() const { return na_; }
  const Actuator& actuator() const { return act_; }

  void time_inputs(double t, SeaInputs& in) const {
    if (current_on_) current_->eval(t, in.V, in.V_dot);
    if (sensors_.on()) {
      const long k = sensors_.sample_index(t);
      if (k != in.noise_k) {
        in.noise = sensors_.noise(k);
        in.noise_k = k;
      }
    }
  }
  // The measurement y = x + n of the sample holding in.
  VesselState measure(const VesselState& x, const SeaInputs& in) const { return measured(x, in.noise); }

  // The plant in the current (plants/current.hpp), `vessel` the plant's parameters.
  static void plant(const VesselParams& vessel, const VesselState& x, const Vec3& tau, const Vec3& tau_d,
                    const SeaInputs& in, Vec3& eta_dot, Vec3& nu_dot) {
    const CosSin cs = x.heading();
    derivative_in_current(vessel, cs.c, cs.s, x, tau, tau_d, in.V, in.V_dot, eta_dot, nu_dot);
  }

 private:
  Actuator act_;
  SensorNoise sensors_;
  std::shared_ptr<const Current> current_;
  bool current_on_;
  int na_;
};

// The sampled-data loop's actuator (docs/mathematics.md section 1.1): the
// command held from the node t_k over the period, the applied input at any
// time of it by the exact form, and the rates that take the actuator states
// from a_k to their exact end value in the period's one Euler step of the
// discrete states (integrators/sampled_data.hpp).
class HeldActuator {
 public:
  // `offset`: where the actuator states lie in the closed-loop state.
  HeldActuator(const SeaLoop& sea, int offset) : act_(sea.actuator()), on_(sea.actuator_on()), offset_(offset) {}
  bool on() const { return on_; }
  // At the node (t_k, x): the rates into f; the period is the stepper's, K dt, the last one ending at t_final.
  void hold(const SimulationParams& sp, double t_k, const Vec3& tau_cmd, const StateVec& x, StateVec& f) {
    const double* a_k = x.data() + offset_;
    double* rates = f.data() + offset_;
    const long n0 = std::lround(t_k / sp.dt), n1 = std::min(n0 + sp.steps_per_control(), sp.steps());
    const double period = static_cast<double>(n1 - n0) * sp.dt;
    t_k_ = t_k;
    cmd_ = tau_cmd;
    double end[Actuator::kStates];
    act_.advance(tau_cmd, a_k, period, end);
    for (int i = 0; i < Actuator::kStates; ++i) {
      a_k_[i] = a_k[i];
      rates[i] = (end[i] - a_k[i]) / period;
    }
  }
  Vec3 applied(double t) const {
    double a[Actuator::kStates];
    act_.advance(cmd_, a_k_, t - t_k_, a);
    return act_.applied(cmd_, a);
  }

 private:
  const Actuator& act_;
  bool on_;
  int offset_;
  double t_k_ = 0, a_k_[Actuator::kStates] = {0, 0};
  Vec3 cmd_ = Vec3::Zero();
};

// The lumped disturbance a nominal-model observer can estimate, from the
// motion itself: tau_lumped = M_n nu' + C_n(nu) nu + D_n nu - tau, with
// C(nu) nu = [-m22 v r, m11 u r, (m22 - m11) u v] (docs/mathematics.md section
// 9.2). In a current it holds the current's forces on the hull too.
inline Vec3 lumped_from_motion(const VesselParams& n, const Vec3& nu, const Vec3& nu_dot, const Vec3& tau) {
  const double u = nu[0], v = nu[1], r = nu[2];
  return Vec3(n.m11 * nu_dot[0] - n.m22 * v * r + n.d11 * u - tau[0],
              n.m22 * nu_dot[1] + n.m11 * u * r + n.d22 * v - tau[1],
              n.m33 * nu_dot[2] + (n.m22 - n.m11) * u * v + n.d33 * r - tau[2]);
}

}  // namespace usv
