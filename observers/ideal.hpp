// Reference observers: "ideal" hands over the true disturbance and its time
// derivative (the upper bound of any observer), "none" hands over zero. Defined in observers/ideal.cpp, a hot source, so that the
// registry that constructs them (cold code, CMakeLists.txt) does not compile their evaluate.
#pragma once

#include <memory>

#include "disturbances/disturbance.hpp"
#include "observers/observer.hpp"

namespace usv {

class IdealObserver final : public Observer {
 public:
  explicit IdealObserver(std::shared_ptr<const Disturbance> truth) : truth_(std::move(truth)) {}
  int state_size() const override;
  void init_state(const VesselState&, double*) const override;
  void evaluate(double t, const VesselState&, const double*, DisturbanceEstimate& est, double*) const override;
  void add_input(const VesselState&, const Vec3&, const double*, double*) const override;
  bool reads_true_disturbance() const override;
  json to_json() const override;

 private:
  std::shared_ptr<const Disturbance> truth_;
};

class NoObserver final : public Observer {
 public:
  int state_size() const override;
  void init_state(const VesselState&, double*) const override;
  void evaluate(double, const VesselState&, const double*, DisturbanceEstimate& est, double*) const override;
  void add_input(const VesselState&, const Vec3&, const double*, double*) const override;
  json to_json() const override;
};

}  // namespace usv
