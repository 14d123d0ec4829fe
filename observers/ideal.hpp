// Reference observers: "ideal" hands over the true disturbance and its time
// derivative (the upper bound of any observer), "none" hands over zero.
#pragma once

#include <memory>

#include "disturbances/disturbance.hpp"
#include "observers/observer.hpp"

namespace usv {

class IdealObserver final : public Observer {
 public:
  explicit IdealObserver(std::shared_ptr<const Disturbance> truth) : truth_(std::move(truth)) {}
  int state_size() const override { return 0; }
  void init_state(const VesselState&, double*) const override {}
  void evaluate(double t, const VesselState&, const double*, DisturbanceEstimate& est, double*) const override {
    est.tau_d_hat = truth_->eval(t);
    est.tau_d_hat_dot = truth_->rate(t);
  }
  void add_input(const VesselState&, const Vec3&, const double*, double*) const override {}
  bool reads_true_disturbance() const override { return true; }
  json to_json() const override { return json{{"type", "ideal"}}; }

 private:
  std::shared_ptr<const Disturbance> truth_;
};

class NoObserver final : public Observer {
 public:
  int state_size() const override { return 0; }
  void init_state(const VesselState&, double*) const override {}
  void evaluate(double, const VesselState&, const double*, DisturbanceEstimate& est, double*) const override {
    est.tau_d_hat.setZero();
    est.tau_d_hat_dot.setZero();
  }
  void add_input(const VesselState&, const Vec3&, const double*, double*) const override {}
  json to_json() const override { return json{{"type", "none"}}; }
};

}  // namespace usv
