// The closed loop as one ODE: the simulator stacks [vessel | controller |
// observer] into one state vector so that one integrator advances all of it
// (as Simulink does). Immutable; derivative() allocates nothing.
#pragma once

#include "experiments/scenario.hpp"

namespace usv {

// Everything recorded at one output instant.
struct Sample {
  double t = 0;
  VesselState x;
  RefPoint ref;
  Vec3 tau = Vec3::Zero();      // applied (after the plant's limits)
  Vec3 tau_cmd = Vec3::Zero();  // commanded by the controller
  Vec3 tau_d = Vec3::Zero();    // true disturbance
  Vec3 tau_d_hat = Vec3::Zero();
  ControlDiagnostics diag;
  bool saturated = false;
  bool has_state_estimate = false;
  Vec3 eta_hat = Vec3::Zero(), nu_hat = Vec3::Zero();
};

// What the simulator checks at every step without a full record.
struct StepInfo {
  bool b_guarded = false;       // the controller hit its |b| >= b_min guard
  bool command_finite = true;   // the commanded tau (before the limits) is finite
};

class ClosedLoop {
 public:
  explicit ClosedLoop(const Scenario& s);
  int size() const { return n_; }
  int controller_offset() const { return 6; }
  int observer_offset() const { return 6 + nc_; }
  StateVec initial_state() const;

  // Continuous-time closed loop: controller and observer evaluated in every stage.
  // `rec`, when given, receives the outputs at (t, x); `info` the per-step
  // checks (cheaper than a full record).
  void derivative(double t, const StateVec& x, StateVec& dx, Sample* rec = nullptr, StepInfo* info = nullptr) const;

  // Sampled-data pieces: the controller/observer evaluated at a sample instant
  // (their state derivatives written into dx), and the vessel alone under a held input.
  Vec3 control(double t, const StateVec& x, StateVec& dx, Sample* rec = nullptr, StepInfo* info = nullptr) const;
  void plant_derivative(double t, const StateVec& x, const Vec3& tau_applied, StateVec& dx) const;

  const Scenario& scenario() const { return s_; }

 private:
  Scenario s_;  // a copy: shares the immutable plug-ins, so the loop outlives its argument
  Vessel vessel_;
  int nc_, no_, n_;
};

inline VesselState vessel_state(const StateVec& x) {
  VesselState s;
  s.eta = x.segment<3>(0);
  s.nu = x.segment<3>(3);
  return s;
}

}  // namespace usv
