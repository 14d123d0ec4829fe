// The closed loop as one ODE: the simulator stacks [vessel | controller |
// observer] into one state vector so that one integrator advances all of it
// (as Simulink does). Immutable; derivative() allocates nothing.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <string>

#include "core/kernels/pairs.hpp"
#include "core/sample.hpp"
#include "experiments/sim/scenario.hpp"
#include "experiments/sim/sea.hpp"

namespace usv {

// What the closed loop reads from time alone: the reference and the true
// disturbance at t, and the sea physics' current and sensor noise.
struct TimeInputs {
  double t = std::numeric_limits<double>::quiet_NaN();
  RefPoint ref;
  Vec3 tau_d = Vec3::Zero();
  SeaInputs sea;
};

// The vessel's part x[0..5] of a closed-loop state, with cos psi, sin psi
// formed once for the whole stage (VesselState::heading). Read as the packets
// RK4 stored it in (core/kernels/pairs.hpp).
inline VesselState vessel_state(const StateVec& x) {
  eigen_assert(x.size() >= 6);
  VesselState s;
  split_vessel_pairs(x.data(), s.eta.data(), s.nu.data());
  s.cache_heading();
  return s;
}

class ClosedLoop {
 public:
  explicit ClosedLoop(const Scenario& s);
  int size() const { return n_; }
  int controller_offset() const { return 6; }
  int observer_offset() const { return 6 + nc_; }
  // The applied input's states (Actuator::kStates of them when the actuator has dynamics).
  int actuator_offset() const { return 6 + nc_ + no_; }
  const SeaLoop& sea() const { return sea_; }
  StateVec initial_state() const;

  // Continuous-time closed loop: controller and observer evaluated in every stage.
  // `rec`, when given, receives the outputs at (t, x); `info` the light node
  // record (per-step checks and what the metrics accumulate).
  void derivative(double t, const StateVec& x, StateVec& dx, Sample* rec = nullptr, StepInfo* info = nullptr) const;
  // The same with the time inputs given (in = time_inputs(t), e.g. from a TimeInputCache).
  // Always inline, so that an RK stage (stage_derivative) joins the integrator's step.
  [[gnu::always_inline]] void derivative(const TimeInputs& in, const StateVec& x, StateVec& dx, Sample* rec = nullptr,
                  StepInfo* info = nullptr) const {
    if (rec || info) {
      node_derivative(in, x, dx, rec, info);
    } else {
      stage_derivative(in, x, dx);
    }
  }
  TimeInputs time_inputs(double t) const;
  void time_inputs(double t, TimeInputs& out) const;  // the same, written into `out`

  // Sampled-data pieces: the controller/observer evaluated at a sample instant
  // (their state derivatives written into dx), and the vessel alone under a held input.
  Vec3 control(double t, const StateVec& x, StateVec& dx, Sample* rec = nullptr, StepInfo* info = nullptr) const;
  // With the time inputs given: reads in.ref, and in.tau_d for `rec` only.
  Vec3 control(const TimeInputs& in, const StateVec& x, StateVec& dx, Sample* rec = nullptr,
               StepInfo* info = nullptr) const;
  // With `info`, also fills its tau_d and tau_d_lumped (from the nu' computed here).
  void plant_derivative(double t, const StateVec& x, const Vec3& tau_applied, StateVec& dx,
                        StepInfo* info = nullptr) const;
  void plant_derivative(const TimeInputs& in, const StateVec& x, const Vec3& tau_applied, StateVec& dx,
                        StepInfo* info = nullptr) const;  // reads in.tau_d

  const Scenario& scenario() const { return s_; }
  // The controller's divergence quantities in `diag` are all finite (Controller::divergence_quantities).
  bool quantities_finite(const ControlDiagnostics& diag) const {
    if (use_.divergence_mask == 3u) return std::isfinite(diag[0]) && std::isfinite(diag[1]);  // the virtual law's s1, s2
    bool ok = true;
    for (int i = 0; i < ControlDiagnostics::kMaxChannels; ++i)
      ok = ok && (!(use_.divergence_mask & (1u << i)) || std::isfinite(diag[i]));
    return ok;
  }
  // The divergence reason of a node whose quantities are not finite.
  const std::string& divergence_what() const { return divergence_what_; }

 private:
  // vs = vessel_state(x), formed once by the caller (a node uses it twice).
  // With sensor noise, control_measured (out of line) forms y = x + n and runs
  // control_body on it; without, control_body runs on x itself.
  Vec3 control_impl(const TimeInputs& in, const VesselState& vs, const StateVec& x, StateVec& dx, Sample* rec,
                    StepInfo* info) const;
  Vec3 control_measured(const TimeInputs& in, const VesselState& vs, const StateVec& x, StateVec& dx, Sample* rec,
                        StepInfo* info) const;
  // vs: the true state (the plant's, the metrics'), y: what the controller and the observer see.
  Vec3 control_body(const TimeInputs& in, const VesselState& vs, const VesselState& y, const StateVec& x,
                    StateVec& dx, Sample* rec, StepInfo* info) const;
  void plant_impl(const TimeInputs& in, const VesselState& vs, const Vec3& tau, StateVec& dx, StepInfo* info) const;
  // A node (recorded): control() then plant_derivative().
  void node_derivative(const TimeInputs& in, const StateVec& x, StateVec& dx, Sample* rec, StepInfo* info) const;
  // An RK stage, nothing recorded: control() and plant_derivative() fused, the
  // vessel state read once and the plant's derivative written straight into
  // dx; the same calls with the same arguments, in the same order. Always
  // inline: the integrator's system calls it without one more call frame per
  // stage. With sensor noise the controller and the observer see y = x + n and
  // the plant x (measured_stage, out of line); without it they see x itself,
  // so no measured state is formed. Both forms run the same body for every
  // plug-in.
  [[gnu::always_inline]] void stage_derivative(const TimeInputs& in, const StateVec& x, StateVec& dx) const {
    const VesselState vs = vessel_state(x);
    if (sea_.sensors_on())
      measured_stage(in, vs, x, dx);
    else
      stage_body(in, vs, vs, x, dx);
  }
  [[gnu::noinline]] void measured_stage(const TimeInputs& in, const VesselState& vs, const StateVec& x,
                                        StateVec& dx) const {
    stage_body(in, vs, sea_.measure(vs, in.sea), x, dx);
  }
  // vs: the true state (the plant's), y: what the controller and the observer see.
  [[gnu::always_inline]] void stage_body(const TimeInputs& in, const VesselState& vs, const VesselState& y,
                                         const StateVec& x, StateVec& dx) const {
    const double* xo = x.data() + 6 + nc_;
    double* const out = dx.data();
    double* xo_dot = out + 6 + nc_;
    DisturbanceEstimate est;
    s_.observer->evaluate(in.t, y, xo, est, xo_dot);
    const Vec3 tau_cmd = s_.controller->compute_stage(in.t, y, in.ref, est, x.data() + 6, out + 6);
    const Vec3 tau = sea_.actuator_on() ? actuate(tau_cmd, x, dx) : vessel_.apply_limits(tau_cmd);
    s_.observer->add_input(y, tau, xo, xo_dot);
    Vec3 eta_dot, nu_dot;
    if (sea_.current_on())
      SeaLoop::plant(vessel_.params(), vs, tau, in.tau_d, in.sea, eta_dot, nu_dot);
    else
      vessel_.derivative(vs, tau, in.tau_d, eta_dot, nu_dot);
    for (int i = 0; i < 3; ++i) {
      out[i] = eta_dot[i];
      out[3 + i] = nu_dot[i];
    }
  }

  // The applied input from the actuator states, their derivative into dx.
  Vec3 actuate(const Vec3& tau_cmd, const StateVec& x, StateVec& dx) const {
    const double* a = x.data() + actuator_offset();
    sea_.actuator().derivative(tau_cmd, a, dx.data() + actuator_offset());
    return sea_.actuator().applied(tau_cmd, a);
  }

  Scenario s_;  // a copy: shares the immutable plug-ins, so the loop outlives its argument
  Vessel vessel_;
  SeaLoop sea_;
  int nc_, no_, n_;
  ChannelUse use_;               // channel_use(controller): the channels a node reads
  std::string divergence_what_;  // how the divergence reason names them
};

// The time inputs of the latest distinct time, for one run (one thread): RK4's
// two mid stages share t + h/2, and its last stage is the next node, so a step
// evaluates the reference and the disturbance twice instead of four times.
// Keyed on the bits of t: a hit returns exactly what the miss at t returned.
// Without `grid_step` a miss is time_inputs(t), bit for bit. With grid_step > 0
// (RK4: dt/2, the spacing of its distinct stage times) the disturbance comes
// from its grid evaluator when the family has one and the observer does not
// hand over the true disturbance itself (Observer::reads_true_disturbance) (Disturbance::grid_evaluator:
// sinusoids advance by the angle-addition recurrence, within the bound stated
// there of eval(t)); the reference is always evaluated directly.
class TimeInputCache {
 public:
  explicit TimeInputCache(const ClosedLoop& loop, double grid_step = 0.0)
      : loop_(loop),
        dist_(grid_step > 0 && !loop.scenario().observer->reads_true_disturbance()
                  ? loop.scenario().disturbance->grid_evaluator(grid_step)
                  : nullptr) {}
  const TimeInputs& at(double t) {
    std::uint64_t bits;
    std::memcpy(&bits, &t, sizeof bits);
    if (!valid_ || bits != bits_) {
      if (dist_) {
        in_.t = t;
        in_.ref = loop_.scenario().reference->eval(t);
        in_.tau_d = dist_->eval(t);
        loop_.sea().time_inputs(t, in_.sea);
      } else {
        loop_.time_inputs(t, in_);
      }
      bits_ = bits;
      valid_ = true;
    }
    return in_;
  }
  bool grid_evaluated() const { return dist_ != nullptr; }

 private:
  const ClosedLoop& loop_;
  std::unique_ptr<DisturbanceGridEvaluator> dist_;  // nullptr: the disturbance's eval()
  TimeInputs in_;
  std::uint64_t bits_ = 0;
  bool valid_ = false;
};

}  // namespace usv
