// The plug-in API (docs/extending.md). A plug-in is a shared object that
// `usvbench --plugin PATH.so` (and usvbench-mpi, on every rank) loads with
// dlopen(RTLD_NOW | RTLD_LOCAL). It defines the two symbols below, both with
// one macro:
//
//   #include "cli/plugin_api.hpp"
//   USVBENCH_PLUGIN(r) {
//     r.add_controller("los_pid", "surge PI + heading PID on LOS guidance", make_los_pid);
//     return 0;
//   }
//
// The loader reads usvbench_plugin_api_version before it calls anything and
// refuses a plug-in built against another version of this API. The plug-in's
// types go into the executable's own registries: the plug-in is linked
// against the headers only (usvbench::plugin), never against libusvbench.a,
// and the executables export their symbols (ENABLE_EXPORTS), so the plug-in's
// references to the library resolve to the executable's one copy.
//
// A program of one's own registers the same way without a shared object:
// register_controller(...) of controllers/controller.hpp and its siblings,
// then usv::cli::run(argc, argv) (cli/entry.hpp).
#pragma once

#include <string>

#include "controllers/controller.hpp"
#include "disturbances/disturbance.hpp"
#include "observers/observer.hpp"
#include "references/reference.hpp"

namespace usv {

// Raised on any change of the classes a plug-in implements or of PluginRegistrar.
// Version 2: Controller declares its named diagnostic channels
// (diagnostic_channels(), ControlDiagnostics as an array of channel values).
constexpr int kPluginApiVersion = 2;

// What a plug-in's registration function receives. The loader keeps what is
// added and registers it only when the function returns 0 and every name is
// free, so a refused plug-in leaves the registries as they were.
class PluginRegistrar {
 public:
  virtual ~PluginRegistrar() = default;
  virtual void add_controller(const std::string& name, const std::string& description,
                              ControllerRegistry::Factory factory) = 0;
  virtual void add_observer(const std::string& name, const std::string& description,
                            ObserverRegistry::Factory factory) = 0;
  virtual void add_reference(const std::string& name, const std::string& description,
                             ReferenceRegistry::Factory factory) = 0;
  virtual void add_disturbance(const std::string& name, const std::string& description,
                               DisturbanceRegistry::Factory factory) = 0;
};

}  // namespace usv

// The names of the two symbols, for dlsym.
#define USVBENCH_PLUGIN_VERSION_SYMBOL "usvbench_plugin_api_version"
#define USVBENCH_PLUGIN_REGISTER_SYMBOL "usvbench_plugin_register"

// Defines the plug-in's version symbol and opens its registration function,
// int usvbench_plugin_register(usv::PluginRegistrar& r, int api_version): it
// returns 0 on success, anything else refuses the plug-in.
#define USVBENCH_PLUGIN(registrar)                                                                          \
  extern "C" __attribute__((visibility("default"))) const int usvbench_plugin_api_version =              \
      usv::kPluginApiVersion;                                                                             \
  extern "C" __attribute__((visibility("default"))) int usvbench_plugin_register(usv::PluginRegistrar&, \
                                                                                 int);                    \
  extern "C" int usvbench_plugin_register(usv::PluginRegistrar& registrar, int /*api_version*/)
