// Observer plug-in interface: a state/disturbance observer that hands tau_d^
// and tau_d^' to the controller. Const and pure like the controllers.
#pragma once

#include <memory>
#include <string>

#include "core/registry.hpp"
#include "core/types.hpp"
#include "plants/vessel.hpp"

namespace usv {

class Disturbance;

struct ObserverContext {
  VesselParams nominal;                     // model the observer is built on
  std::shared_ptr<const Disturbance> truth;  // only the "ideal" observer reads it (and co-owns it)
};

class Observer {
 public:
  virtual ~Observer() = default;
  virtual int state_size() const = 0;
  virtual void init_state(const VesselState& x0, double* xo) const = 0;
  // tau_d^, tau_d^' and the state derivative with the input term left out.
  // tau_d^ never depends on the current input, so there is no algebraic loop.
  virtual void evaluate(double t, const VesselState& x, const double* xo, DisturbanceEstimate& est,
                        double* xo_dot) const = 0;
  // Adds the input-dependent part of the state derivative for the applied tau.
  virtual void add_input(const VesselState& x, const Vec3& tau, const double* xo, double* xo_dot) const = 0;
  // True when the estimate is the true disturbance itself ("ideal"): the loop
  // then gives the plant the disturbance's own eval(t) too (no grid evaluator,
  // TimeInputCache), so that estimate and truth agree bit for bit.
  virtual bool reads_true_disturbance() const { return false; }
  // Estimated eta and nu where the observer has them (NESO: z1^, J^T z2^).
  virtual bool state_estimate(const VesselState&, const double*, Vec3&, Vec3&) const { return false; }
  virtual json to_json() const = 0;
};

using ObserverRegistry = Registry<Observer, ObserverContext>;
const ObserverRegistry& observer_registry();
// Adds a observer type from outside the library (docs/extending.md): before any run;
// a name already registered is an InputError naming it. `origin` says where it
// came from (shown by `usvbench list`), e.g. the program's or the plug-in's name.
void register_observer(const std::string& name, const std::string& description, ObserverRegistry::Factory factory,
                 const std::string& origin = "the program");

}  // namespace usv
