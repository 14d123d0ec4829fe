#include "integrators/dormand_prince.hpp"
#include "integrators/integrator.hpp"
#include "integrators/rk4.hpp"

namespace usv {

const IntegratorRegistry& integrator_registry() {
  static const IntegratorRegistry reg = [] {
    IntegratorRegistry r("integrator");
    r.add("rk4", "fixed-step 4th-order Runge-Kutta (simulation.dt)",
          [](const json&, const std::string&, const IntegratorSettings& s) { return std::make_unique<Rk4Stepper>(s); });
    r.add("dp5",
          "adaptive Dormand-Prince 5(4) with dense output, simulation.rtol/atol/max_step (the open counterpart of "
          "ode45)",
          [](const json&, const std::string&, const IntegratorSettings& s) { return std::make_unique<Dp5Stepper>(s); });
    return r;
  }();
  return reg;
}

}  // namespace usv
