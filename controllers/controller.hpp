// Controller plug-in interface. A controller is const and a pure function of
// (t, measured state, reference, disturbance estimate, its own state slice):
// one instance serves every thread of a sweep. Its continuous-time states
// (integrals, BINN activities, filters) are integrated by the simulator
// together with the vessel.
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

struct ControllerContext {
  VesselParams nominal;       // the model the controller is designed on
  VirtualLawParams guidance;  // the scenario's virtual law (section `guidance`)
};

class Controller {
 public:
  virtual ~Controller() = default;
  virtual int state_size() const = 0;
  virtual void init_state(const VesselState& x0, const RefPoint& ref0, double* xc) const = 0;
  // Returns the commanded tau = [tau_u, 0, tau_r] and writes d(xc)/dt.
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

  // The virtual law (eq. 8-11, 38) the controller tracks: the scenario's
  // guidance, with the keys of guidance_overrides() taken from its own section.
  virtual const VirtualLawGains& virtual_law_gains() const = 0;
  // Keys of the controller section that override the scenario's guidance
  // (k1, k2, D, eq38_cross_gains); empty when it follows the scenario's.
  virtual std::vector<std::string> guidance_overrides() const = 0;
  bool overrides_guidance() const { return !guidance_overrides().empty(); }

  // Names of the extra internals written into ControlDiagnostics::extra[0..n-1]
  // (at most ControlDiagnostics::kMaxExtra); recorded as trajectory columns.
  virtual std::vector<std::string> extra_diagnostic_names() const { return {}; }
};

using ControllerRegistry = Registry<Controller, ControllerContext>;
const ControllerRegistry& controller_registry();

}  // namespace usv
