#include "experiments/sim/closed_loop.hpp"

#include <cmath>
#include <limits>
#include <vector>

namespace usv {
namespace {
// "s1 or s2": the divergence quantities as the controller declares them.
std::string divergence_names(const Controller& c) {
  std::string s;
  for (const auto& q : c.divergence_quantities()) s += (s.empty() ? "" : " or ") + q;
  return s;
}
}  // namespace

ClosedLoop::ClosedLoop(const Scenario& s)
    : s_(s), vessel_(s.vessel), sea_(s), nc_(s.controller->state_size()), no_(s.observer->state_size()),
      n_(6 + nc_ + no_ + sea_.actuator_states()),
      use_(channel_use(*s.controller)),
      divergence_what_((s.controller->divergence_quantities() == std::vector<std::string>{"s1", "s2"}
                            ? "sliding surface "
                            : "controller quantity ") +
                       divergence_names(*s.controller) + " is not finite") {}

StateVec ClosedLoop::initial_state() const {
  StateVec x = StateVec::Zero(n_);
  VesselState x0;
  x0.eta = s_.initial.eta;
  x0.nu = s_.initial.nu;
  x.segment<3>(0) = x0.eta;
  x.segment<3>(3) = x0.nu;
  // The controller and the observer start from the first measurement.
  const VesselState y0 = sea_.sensors_on() ? sea_.measure(x0, time_inputs(0.0).sea) : x0;
  s_.controller->init_state(y0, s_.reference->eval(0.0), x.data() + 6);
  s_.observer->init_state(y0, x.data() + 6 + nc_);
  return x;
}

TimeInputs ClosedLoop::time_inputs(double t) const {
  TimeInputs in;
  time_inputs(t, in);
  return in;
}

void ClosedLoop::time_inputs(double t, TimeInputs& out) const {
  out.t = t;
  out.ref = s_.reference->eval(t);
  out.tau_d = s_.disturbance->eval(t);
  sea_.time_inputs(t, out.sea);
}

Vec3 ClosedLoop::control(double t, const StateVec& x, StateVec& dx, Sample* rec, StepInfo* info) const {
  TimeInputs in;  // the disturbance only for the record: the control law never reads it
  in.t = t;
  in.ref = s_.reference->eval(t);
  if (rec) in.tau_d = s_.disturbance->eval(t);
  sea_.time_inputs(t, in.sea);
  return control(in, x, dx, rec, info);
}

Vec3 ClosedLoop::control(const TimeInputs& in, const StateVec& x, StateVec& dx, Sample* rec, StepInfo* info) const {
  return control_impl(in, vessel_state(x), x, dx, rec, info);
}

// control() and plant_derivative() as always-inline bodies: a node evaluates
// both (node_derivative) without two more call frames per step; the public
// functions are these bodies.
[[gnu::always_inline]] inline Vec3 ClosedLoop::control_body(const TimeInputs& in, const VesselState& vs,
                                                           const VesselState& y, const StateVec& x, StateVec& dx,
                                                           Sample* rec, StepInfo* info) const {
  const double t = in.t;
  const RefPoint& ref = in.ref;
  DisturbanceEstimate est;
  const double* xo = x.data() + 6 + nc_;
  double* xo_dot = dx.data() + 6 + nc_;
  s_.observer->evaluate(t, y, xo, est, xo_dot);
  // Recorded: the diagnostics straight into the record. Otherwise into a
  // record of this frame: a node reads only the channels of use_.
  ControlDiagnostics local;
  if (rec) rec->diag = ControlDiagnostics{};
  ControlDiagnostics& diag = rec ? rec->diag : local;
  const Vec3 tau_cmd = s_.controller->compute(t, y, ref, est, x.data() + 6, dx.data() + 6, diag);
  const Vec3 tau = sea_.actuator_on() ? actuate(tau_cmd, x, dx) : vessel_.apply_limits(tau_cmd);
  s_.observer->add_input(y, tau, xo, xo_dot);
  if (info) {
    info->t = t;
    const double xe = vs.eta[0] - ref.xd, ye = vs.eta[1] - ref.yd;
    info->ep = std::sqrt(xe * xe + ye * ye);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    info->ue = use_.ue >= 0 ? diag[use_.ue] : nan;  // null velocity error metrics without them
    info->ve = use_.ve >= 0 ? diag[use_.ve] : nan;
    info->tau = tau;
    info->tau_d_hat = est.tau_d_hat;
    info->saturated = vessel_.saturated(tau_cmd);
    info->rate_saturated = sea_.actuator_on() && sea_.actuator().rate_limited(tau_cmd, x.data() + actuator_offset());
    info->b_guarded = use_.b_guarded >= 0 && diag[use_.b_guarded] != 0.0;
    info->command_finite = tau_cmd.allFinite();
    // A surface can overflow while sat() keeps the command finite (|ue|^(p1/q1) for a huge p1/q1).
    info->surfaces_finite = quantities_finite(diag);
  }
  if (rec) {
    rec->t = t;
    rec->x = vs;
    rec->ref = ref;
    rec->tau = tau;
    rec->tau_cmd = tau_cmd;
    rec->tau_d = in.tau_d;
    rec->tau_d_hat = est.tau_d_hat;
    rec->saturated = vessel_.saturated(tau_cmd);
    rec->has_state_estimate = s_.observer->state_estimate(y, xo, rec->eta_hat, rec->nu_hat);
  }
  return tau;
}

[[gnu::noinline]] Vec3 ClosedLoop::control_measured(const TimeInputs& in, const VesselState& vs, const StateVec& x,
                                                    StateVec& dx, Sample* rec, StepInfo* info) const {
  return control_body(in, vs, sea_.measure(vs, in.sea), x, dx, rec, info);
}

[[gnu::always_inline]] inline Vec3 ClosedLoop::control_impl(const TimeInputs& in, const VesselState& vs,
                                                           const StateVec& x, StateVec& dx, Sample* rec,
                                                           StepInfo* info) const {
  if (sea_.sensors_on()) return control_measured(in, vs, x, dx, rec, info);
  return control_body(in, vs, vs, x, dx, rec, info);
}

void ClosedLoop::plant_derivative(double t, const StateVec& x, const Vec3& tau, StateVec& dx, StepInfo* info) const {
  TimeInputs in;  // the plant reads the disturbance only
  in.t = t;
  in.tau_d = s_.disturbance->eval(t);
  sea_.time_inputs(t, in.sea);
  plant_derivative(in, x, tau, dx, info);
}

void ClosedLoop::plant_derivative(const TimeInputs& in, const StateVec& x, const Vec3& tau, StateVec& dx,
                                  StepInfo* info) const {
  plant_impl(in, vessel_state(x), tau, dx, info);
}

[[gnu::always_inline]] inline void ClosedLoop::plant_impl(const TimeInputs& in, const VesselState& vs,
                                                         const Vec3& tau, StateVec& dx, StepInfo* info) const {
  const Vec3& tau_d = in.tau_d;
  Vec3 eta_dot, nu_dot;
  if (sea_.current_on())
    SeaLoop::plant(vessel_.params(), vs, tau, tau_d, in.sea, eta_dot, nu_dot);
  else
    vessel_.derivative(vs, tau, tau_d, eta_dot, nu_dot);
  dx.segment<3>(0) = eta_dot;
  dx.segment<3>(3) = nu_dot;
  if (info) {
    info->tau_d = tau_d;
    // In a current the plant is not eq. 3, so the lumped disturbance comes from the motion itself.
    info->tau_d_lumped = sea_.current_on() ? lumped_from_motion(s_.nominal, vs.nu, nu_dot, tau)
                                           : lumped_disturbance(s_.nominal, vessel_.params(), vs.nu, nu_dot, tau_d);
  }
}

void ClosedLoop::derivative(double t, const StateVec& x, StateVec& dx, Sample* rec, StepInfo* info) const {
  derivative(time_inputs(t), x, dx, rec, info);
}

void ClosedLoop::node_derivative(const TimeInputs& in, const StateVec& x, StateVec& dx, Sample* rec,
                                 StepInfo* info) const {
  const VesselState vs = vessel_state(x);
  const Vec3 tau = control_impl(in, vs, x, dx, rec, info);
  plant_impl(in, vs, tau, dx, info);
}

}  // namespace usv
