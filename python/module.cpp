// The compiled part of the Python package usvbench (python/usvbench/__init__.py
// is the API, docs/python.md). Every entry point releases the GIL while C++
// runs, installs usvbench's signal handlers for that time (host_signals.hpp) and
// turns bad input into ValueError with the CLI's message.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdio>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "cli/entry.hpp"
#include "controllers/controller.hpp"
#include "core/interrupt.hpp"
#include "core/io.hpp"
#include "core/params.hpp"
#include "disturbances/disturbance.hpp"
#include "experiments/run/run.hpp"
#include "experiments/sim/scenario.hpp"
#include "integrators/integrator.hpp"
#include "observers/observer.hpp"
#include "python/array_recorder.hpp"
#include "python/host_signals.hpp"
#include "python/py_plugins.hpp"
#include "python/pursuit_law.hpp"
#include "python/py_controller.hpp"
#include "references/reference.hpp"

namespace py = pybind11;

namespace usv::python {
namespace {

// Runs f with the GIL released and the host's signals handled; maps the
// library's errors to Python's as the CLI maps them to exit codes.
template <class F>
void guarded(F&& f) {
  HostSignals signals;
  try {
    f(signals);
  } catch (const Interrupted&) {
    signals.finish_and_raise();  // throws: a signal arrived
    throw;
  } catch (const InputError& e) {
    throw py::value_error(cli::capped(e.what()));
  } catch (const IoError& e) {
    PyErr_SetString(PyExc_OSError, printable(e.what()).c_str());
    throw py::error_already_set();
  }
  signals.finish_and_raise();
}

json scenario_json(const std::string& source, bool is_path) {
  if (!is_path) return json::parse(source);  // json.dumps of a dict: valid JSON
  json j = load_json_file(source);
  if (!j.is_object())
    throw InputError(source + ": a scenario must be a JSON object (got " + std::string(j.type_name()) + ")");
  return j;
}

py::dict status_dict(const RunStatus& st) {
  py::dict d;
  d["diverged"] = st.diverged;
  d["diverged_time"] = st.diverged_time;
  d["diverged_reason"] = st.diverged_reason;
  d["t_end"] = st.t_end;
  d["steps"] = st.steps;
  d["rejected_steps"] = st.rejected_steps;
  d["samples"] = st.samples;
  d["wall_seconds"] = st.wall_seconds;
  return d;
}

// (metrics JSON text, resolved scenario JSON text, [(column, array)], status).
py::tuple simulate(const std::string& source, bool is_path, const std::vector<std::string>& sets,
                   const py::object& controller) {
  py::tuple result;
  guarded([&](HostSignals&) {
    json j = scenario_json(source, is_path);
    apply_overrides(j, sets);
    Scenario s = build_scenario(j);
    if (!controller.is_none()) {
      std::shared_ptr<const Controller> c;
      if (py::isinstance<PursuitGains>(controller))
        c = std::make_shared<const PursuitLaw>(controller.cast<PursuitGains>(), s.guidance);
      else
        c = std::make_shared<const PyController>(controller, s.guidance);
      const int actuator_states = s.vessel.actuator_dynamics() ? 2 : 0;
      if (6 + c->state_size() + s.observer->state_size() + actuator_states > kMaxStateSize)
        throw InputError("controller/observer: closed-loop state exceeds " + std::to_string(kMaxStateSize));
      s.controller = std::move(c);
    }
    channel_use(*s.controller);  // its channel declarations, checked as build_scenario checks them
    ArrayRecorder rec(s.controller->diagnostic_channels());
    RunOutcome r;
    {
      py::gil_scoped_release nogil;
      r = run_in_memory(s, &rec);
    }
    py::list cols;
    for (std::size_t i = 0; i < rec.names().size(); ++i) {
      const auto& v = rec.columns()[i];
      cols.append(py::make_tuple(rec.names()[i], py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data())));
    }
    result = py::make_tuple(r.metrics_json.dump(), r.resolved_scenario.dump(), cols, status_dict(r.status));
  });
  return result;
}

// The command line in this process: (exit code, message of a failure). One
// at a time: a command sets process-wide state (the progress mode).
py::tuple run_cli(const std::vector<std::string>& args) {
  static std::mutex one_command;
  int rc = 0;
  std::string message;
  guarded([&](HostSignals&) {
    std::vector<std::string> a{"usvbench"};
    a.insert(a.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& s : a) argv.push_back(s.data());
    argv.push_back(nullptr);
    py::gil_scoped_release nogil;
    const std::lock_guard<std::mutex> lock(one_command);
    rc = cli::run(static_cast<int>(a.size()), argv.data(), &message);
    std::fflush(stdout);
    std::fflush(stderr);
  });
  return py::make_tuple(rc, message);
}

std::string defaults(const std::vector<std::string>& sets) {
  std::string out;
  guarded([&](HostSignals&) {
    json j = json::object();
    apply_overrides(j, sets);
    out = build_scenario(j).resolved().dump();
  });
  return out;
}

template <class R>
py::dict family(const R& reg) {
  py::dict d;
  for (const auto& [name, desc] : reg.list()) d[py::str(name)] = desc;
  return d;
}

py::dict list_plugins() {
  py::dict d;
  d["references"] = family(reference_registry());
  d["disturbances"] = family(disturbance_registry());
  d["controllers"] = family(controller_registry());
  d["observers"] = family(observer_registry());
  d["integrators"] = family(integrator_registry());
  return d;
}

}  // namespace
}  // namespace usv::python

PYBIND11_MODULE(_usvbench, m) {
  m.doc() = "usvbench's C++ core (use the package usvbench, docs/python.md)";
  m.def("simulate", &usv::python::simulate, py::arg("source"), py::arg("is_path"), py::arg("sets"),
        py::arg("controller"));
  m.def("run_cli", &usv::python::run_cli, py::arg("args"));
  m.def("defaults", &usv::python::defaults, py::arg("sets"));
  m.def("list_plugins", &usv::python::list_plugins);
  m.attr("version") = usv::cli::kVersion;
  usv::python::bind_plugins(m);
  using usv::python::PursuitGains;
  py::class_<PursuitGains>(m, "PursuitGains", "The C++ twin of examples/python/prototype_controller.py's law")
      .def(py::init<>())
      .def_readwrite("m11", &PursuitGains::m11)
      .def_readwrite("m22", &PursuitGains::m22)
      .def_readwrite("m33", &PursuitGains::m33)
      .def_readwrite("d11", &PursuitGains::d11)
      .def_readwrite("d33", &PursuitGains::d33)
      .def_readwrite("kp", &PursuitGains::kp)
      .def_readwrite("ku", &PursuitGains::ku)
      .def_readwrite("ki", &PursuitGains::ki)
      .def_readwrite("kpsi", &PursuitGains::kpsi)
      .def_readwrite("kr", &PursuitGains::kr);
}
