// Controller plug-in interface: what every controller has. A controller is
// const and a pure function of (t, measured state, reference, disturbance
// estimate, its own state slice): one instance serves every thread of a sweep.
// Its continuous-time states (integrals, BINN activities, filters) are
// integrated by the simulator together with the vessel. The controllers on
// the paper's virtual law add its queries (VirtualLawQueries,
// controllers/virtual_law_controller.hpp).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "controllers/virtual_control.hpp"
#include "core/registry.hpp"
#include "core/types.hpp"
#include "plants/vessel.hpp"

namespace usv {

class Disturbance;

// What the scenario hands to every controller factory. `guidance` is the
// scenario's virtual law (section `guidance`): read by the controllers on it
// (VirtualLawController), ignored by any other.
struct ControllerContext {
  VesselParams nominal;       // the model the controller is designed on
  VirtualLawParams guidance;  // the scenario's virtual law (section `guidance`)
};

class Controller {
 public:
  virtual ~Controller() = default;
  virtual int state_size() const = 0;
  virtual void init_state(const VesselState& x0, const RefPoint& ref0, double* xc) const = 0;
  // Returns the commanded tau = [tau_u, 0, tau_r], writes d(xc)/dt and the
  // values of diagnostic_channels() into diag[0..n-1].
  virtual Vec3 compute(double t, const VesselState& x, const RefPoint& ref,
                       const DisturbanceEstimate& d_hat, const double* xc, double* xc_dot,
                       ControlDiagnostics& diag) const = 0;
  // compute() in an RK stage, whose diagnostics nobody reads (the closed
  // loop's fused stage path). The default calls compute() with a record of
  // its own frame; a controller may override it to skip writing them.
  virtual Vec3 compute_stage(double t, const VesselState& x, const RefPoint& ref, const DisturbanceEstimate& d_hat,
                             const double* xc, double* xc_dot) const {
    ControlDiagnostics scratch;
    return compute(t, x, ref, d_hat, xc, xc_dot, scratch);
  }
  virtual json to_json() const = 0;  // resolved parameters, including "type"

  // The controller's named diagnostic channels, declared once: compute()
  // writes channel i into diag[i] (at most ControlDiagnostics::kMaxChannels),
  // every one of them, nothing else. Unique, non-empty names, none of them a
  // harness column of trajectory.csv (core/trajectory_columns.hpp); each is
  // one trajectory column. The run loop reads "ue" and "ve" (the velocity
  // error metrics, null without them) and "b_guarded" (1 when the |b| >= b_min
  // guard is active; b_guarded_steps counts 0 without it) when declared.
  virtual std::vector<std::string> diagnostic_channels() const { return {}; }
  // The channels the run loop checks at every node: a run whose quantity is
  // not finite has diverged. Each is one of diagnostic_channels();
  // build_scenario rejects any other. Empty: only the command and the state
  // derivative are checked (always).
  virtual std::vector<std::string> divergence_quantities() const { return {}; }
};

using ControllerRegistry = Registry<Controller, ControllerContext>;
const ControllerRegistry& controller_registry();
// Adds a controller type from outside the library (docs/extending.md): before any run;
// a name already registered is an InputError naming it. `origin` says where it
// came from (shown by `usvbench list`), e.g. the program's or the plug-in's name.
void register_controller(const std::string& name, const std::string& description, ControllerRegistry::Factory factory,
                 const std::string& origin = "the program");
// Removes a type registered by register_controller (the Python module's
// controllers registered for one call); false if there is none.
bool unregister_controller(const std::string& name);
// The type name of a controller written in Python in a resolved scenario
// (python/py_controller.hpp): reserved, register_controller refuses it.
constexpr const char* kReservedControllerType = "python";

}  // namespace usv
