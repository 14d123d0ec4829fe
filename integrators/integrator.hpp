// The integrator interface the simulator runs one loop over (docs/mathematics.md
// section 8.6), and the name -> factory registry behind simulation.integrator.
//
// Protocol: the caller evaluates the system at every node (the start t0, and the
// end of every accepted step) itself, because it checks and records there, and
// hands that derivative to step(). A step is one accepted step [t0, t1] (rejected
// attempts stay inside step()). Output samples at instants inside the last step
// come from dense_output().
#pragma once

#include <memory>
#include <string>

#include "core/registry.hpp"
#include "core/types.hpp"

namespace usv {

// x' = f(t, x). Implementations allocate nothing.
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  virtual void derivative(double t, const StateVec& x, StateVec& dx) const = 0;
};

// What every integrator reads (keys of the simulation section).
struct IntegratorSettings {
  double t_final = 0;
  double dt = 1e-3;        // rk4: the step; dp5: the first step
  double rtol = 1e-6, atol = 1e-8;
  double max_step = 0.1;   // dp5: no step is longer
  double h_min = 1e-12;    // dp5: a smaller step stops the run ("step size underflow")
  long max_attempts = 20'000'000;  // dp5: more step attempts stop the run (hang guard)
};

// One accepted step [t0, t1], or why none could be accepted.
struct StepResult {
  bool ok = true;
  double t0 = 0, t1 = 0;
  std::string error;
};

class Stepper {
 public:
  virtual ~Stepper() = default;
  // Starts at the node (t0, x0) of the system f (which must outlive the stepper's use).
  virtual void initialise(const OdeSystem& f, double t0, const StateVec& x0) = 0;
  // One accepted step from the current node, whose derivative f0 = f(t(), x())
  // the caller evaluated. Never steps beyond the end.
  virtual StepResult step(const StateVec& f0) = 0;
  virtual double t() const = 0;                // the current node
  virtual const StateVec& x() const = 0;
  virtual bool finished() const = 0;           // the current node is the end of the run
  // Fixed-grid integrators: the grid spacing (node times are exactly n * grid(),
  // and output instants must lie on the grid); 0 for adaptive ones.
  virtual double grid() const { return 0.0; }
  // The state at t in [t0, t1] of the last accepted step. Returns the time that
  // state belongs to: t itself for a continuous extension, the grid instant
  // nearest t for a fixed-grid integrator.
  virtual double dense_output(double t, StateVec& x) const = 0;
  virtual long rejected_steps() const { return 0; }
};

using IntegratorRegistry = Registry<Stepper, IntegratorSettings>;
const IntegratorRegistry& integrator_registry();

}  // namespace usv
