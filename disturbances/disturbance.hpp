// External disturbance tau_d(t) = [tau_du, tau_dv, tau_dr] in the body frame
// (eq. 2), with its time derivative (the ideal observer hands it to the yaw law).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "core/registry.hpp"
#include "core/types.hpp"

namespace usv {

// A per-run evaluator of one disturbance (one thread, never shared) for times
// that mostly advance on a fixed grid, e.g. RK4's stage times n dt, n dt + dt/2:
// a family may carry state from one call to the next (sinusoids: the angle-
// addition recurrence) and states how far its values may lie from eval(t).
class DisturbanceGridEvaluator {
 public:
  virtual ~DisturbanceGridEvaluator() = default;
  virtual Vec3 eval(double t) = 0;
};

class Disturbance {
 public:
  virtual ~Disturbance() = default;
  virtual Vec3 eval(double t) const = 0;
  virtual Vec3 rate(double t) const = 0;
  virtual json to_json() const = 0;  // resolved parameters, including "type"
  // An evaluator for one run whose successive times are mostly `step` apart
  // (it must handle any time, falling back to eval's computation); it refers to
  // this disturbance, which must outlive it. nullptr: the family has none, use eval().
  virtual std::unique_ptr<DisturbanceGridEvaluator> grid_evaluator(double /*step*/) const { return nullptr; }
};

// Random disturbance families draw from this seed (a pure function of the run).
struct DisturbanceContext {
  std::uint64_t seed = 0;
  // Simulated duration [s] when the builder knows it (simulation.t_final);
  // 0 = unknown. Families that precompute a realisation (gauss_markov) cover
  // [0, horizon] when their own "horizon" key is null.
  double horizon = 0.0;
};
using DisturbanceRegistry = Registry<Disturbance, DisturbanceContext>;
const DisturbanceRegistry& disturbance_registry();
// Adds a disturbance type from outside the library (docs/extending.md): before any run;
// a name already registered is an InputError naming it. `origin` says where it
// came from (shown by `usvbench list`), e.g. the program's or the plug-in's name.
void register_disturbance(const std::string& name, const std::string& description, DisturbanceRegistry::Factory factory,
                 const std::string& origin = "the program");

}  // namespace usv
