// A controller written in Python, run by the C++ run loop (usvbench.simulate(...,
// controller=obj), docs/python.md). The object has
//   state_size                       an int (attribute or method): its own states
//   init_state(x, ref)               -> state_size floats (optional when 0)
//   compute(t, x, ref, d_hat, xc)    -> (tau_u, tau_r[, xc_dot[, diagnostics]])
// with x = (x, y, psi, u, v, r) the measured state, ref = (xd, yd, xd1, yd1,
// xd2, yd2, xd3, yd3), d_hat = (tau_du, tau_dv, tau_dr) the observer's
// estimate, xc and xc_dot tuples/sequences of state_size floats. An optional
//   diagnostic_channels              a sequence of names (attribute or method)
// declares its diagnostic channels (Controller::diagnostic_channels, default
// none); diagnostics is then a dict {name: value} with every one of them, or
// a sequence of their values in that order. Every call takes the GIL, so one
// run at a time uses it, single-threaded; a Python exception unwinds the run
// and reaches the caller.
#pragma once

#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "controllers/controller.hpp"

namespace usv::python {

class PyController final : public Controller {
 public:
  // Reads state_size and the methods (GIL held); TypeError/ValueError on a
  // missing method or a state_size that is no int in 0..kMaxStateSize.
  // `resolved` is its to_json() (null: {"type": "python", "class": ...}).
  PyController(pybind11::object obj, const VirtualLawParams& guidance, json resolved = json());
  ~PyController() override;

  int state_size() const override { return n_; }
  void init_state(const VesselState& x0, const RefPoint& ref0, double* xc) const override;
  Vec3 compute(double t, const VesselState& x, const RefPoint& ref, const DisturbanceEstimate& d_hat,
               const double* xc, double* xc_dot, ControlDiagnostics& diag) const override;
  json to_json() const override;  // `resolved`, or {"type": "python", "class": the class's qualified name}
  std::vector<std::string> diagnostic_channels() const override { return channels_; }

 private:
  pybind11::object obj_, compute_, init_;
  int n_ = 0;
  std::string class_name_, compute_where_;  // the class; "controller CLASS.compute" for messages
  json resolved_;
  std::vector<std::string> channels_;  // diagnostic_channels of the object
};

}  // namespace usv::python
