// The closed loop as one ODE: the simulator stacks [vessel | controller |
// observer] into one state vector so that one integrator advances all of it
// (as Simulink does). Immutable; derivative() allocates nothing.
#pragma once

#include "core/sample.hpp"
#include "experiments/scenario.hpp"

namespace usv {

class ClosedLoop {
 public:
  explicit ClosedLoop(const Scenario& s);
  int size() const { return n_; }
  int controller_offset() const { return 6; }
  int observer_offset() const { return 6 + nc_; }
  StateVec initial_state() const;

  // Continuous-time closed loop: controller and observer evaluated in every stage.
  // `rec`, when given, receives the outputs at (t, x); `info` the light node
  // record (per-step checks and what the metrics accumulate).
  void derivative(double t, const StateVec& x, StateVec& dx, Sample* rec = nullptr, StepInfo* info = nullptr) const;

  // Sampled-data pieces: the controller/observer evaluated at a sample instant
  // (their state derivatives written into dx), and the vessel alone under a held input.
  Vec3 control(double t, const StateVec& x, StateVec& dx, Sample* rec = nullptr, StepInfo* info = nullptr) const;
  // With `info`, also fills its tau_d and tau_d_lumped (from the nu' computed here).
  void plant_derivative(double t, const StateVec& x, const Vec3& tau_applied, StateVec& dx,
                        StepInfo* info = nullptr) const;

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
