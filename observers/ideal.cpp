#include "observers/ideal.hpp"

namespace usv {

int IdealObserver::state_size() const { return 0; }
void IdealObserver::init_state(const VesselState&, double*) const {}
void IdealObserver::evaluate(double t, const VesselState&, const double*, DisturbanceEstimate& est, double*) const {
  est.tau_d_hat = truth_->eval(t);
  est.tau_d_hat_dot = truth_->rate(t);
}
void IdealObserver::add_input(const VesselState&, const Vec3&, const double*, double*) const {}
bool IdealObserver::reads_true_disturbance() const { return true; }
json IdealObserver::to_json() const { return json{{"type", "ideal"}}; }

int NoObserver::state_size() const { return 0; }
void NoObserver::init_state(const VesselState&, double*) const {}
void NoObserver::evaluate(double, const VesselState&, const double*, DisturbanceEstimate& est, double*) const {
  est.tau_d_hat.setZero();
  est.tau_d_hat_dot.setZero();
}
void NoObserver::add_input(const VesselState&, const Vec3&, const double*, double*) const {}
json NoObserver::to_json() const { return json{{"type", "none"}}; }

}  // namespace usv
