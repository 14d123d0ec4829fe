// Plug-ins from Python (docs/python.md): usvbench.load_plugin(PATH.so), and
// controllers written in Python registered under a type name for one
// montecarlo/tune/benchmark call (usvbench.montecarlo(..., controllers={...})).
#pragma once

#include <pybind11/pybind11.h>

namespace usv::python {

// Adds load_plugin, register_controller and unregister_controller to the module.
void bind_plugins(pybind11::module_& m);

}  // namespace usv::python
