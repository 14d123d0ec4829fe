#include "python/py_plugins.hpp"

#include <memory>
#include <string>
#include <utility>

#include "cli/plugins.hpp"
#include "controllers/controller.hpp"
#include "core/params.hpp"
#include "python/py_controller.hpp"
#include "python/pursuit_law.hpp"

namespace py = pybind11;

namespace usv::python {
namespace {

// A C++ plug-in, as `--plugin PATH` does; a file loaded before (by this call or
// by a command line's --plugin) is not loaded again. InputError: ValueError.
void load_plugin(const std::string& path) {
  try {
    if (!cli::loaded_before(path, cli::loaded_plugins().size())) cli::load_plugin(path);
  } catch (const InputError& e) {
    throw py::value_error(e.what());
  }
}

// The Python factory, released with the GIL held wherever the registry drops it.
struct Factory {
  py::object f;
  std::string shown;  // its qualified name, for the messages
  ~Factory() {
    py::gil_scoped_acquire gil;
    f = py::object();
  }
};

// Registers `name` as a controller type whose instances the callable `factory`
// makes from the section's keys: factory(**section without "type"), a Python
// controller object (or usvbench.pursuit_law_cpp's gains, run as its C++ law).
// The run loop calls it from whatever thread builds the scenario, so it takes the GIL.
void register_controller_type(const std::string& name, py::object factory) {
  if (!PyCallable_Check(factory.ptr()))
    throw py::value_error("controllers[\"" + name + "\"]: must be a class or a callable making the controller (got " +
                          std::string(py::str(py::type::of(factory).attr("__name__"))) + ")");
  auto fac = std::make_shared<Factory>();
  fac->shown = py::hasattr(factory, "__qualname__") ? std::string(py::str(factory.attr("__qualname__")))
                                                     : std::string(py::repr(factory));
  fac->f = std::move(factory);
  auto make = [fac, name](const json& section, const std::string& path,
                          const ControllerContext& ctx) -> std::unique_ptr<Controller> {
    py::gil_scoped_acquire gil;
    json params = section;
    params.erase("type");
    py::object obj;
    try {
      const py::dict kwargs = py::module_::import("json").attr("loads")(params.dump());
      obj = fac->f(**kwargs);
    } catch (py::error_already_set& e) {  // its type and message, without the traceback
      throw InputError(path + ": " + fac->shown + "(...) refused the parameters " + params.dump() + ": " +
                       std::string(py::str(e.type().attr("__name__"))) + ": " + std::string(py::str(e.value())));
    }
    if (py::isinstance<PursuitGains>(obj))  // usvbench.pursuit_law_cpp: the C++ twin of the example's law
      return std::make_unique<PursuitLaw>(obj.cast<PursuitGains>(), ctx.guidance);
    json resolved = section;
    resolved["type"] = name;
    try {
      return std::make_unique<PyController>(obj, ctx.guidance, resolved);
    } catch (const py::builtin_exception& e) {  // a missing method, a bad state_size
      throw InputError(path + ": " + e.what());
    }
  };
  try {
    register_controller(name, "controller written in Python: " + fac->shown, make, "Python (" + fac->shown + ")");
  } catch (const InputError& e) {
    throw py::value_error(e.what());
  }
}

}  // namespace

void bind_plugins(py::module_& m) {
  m.def("load_plugin", &load_plugin, py::arg("path"), py::call_guard<py::gil_scoped_release>());
  m.def("register_controller", &register_controller_type, py::arg("name"), py::arg("factory"));
  m.def("unregister_controller", &unregister_controller, py::arg("name"));
}

}  // namespace usv::python
