// The plug-ins of tests/plugin_cli_test.cpp, one shared object per variant
// (PLUGIN_VARIANT, tests/CMakeLists.txt):
//   1 good: a controller "test_pd" (a copy of the example's los_pid under another name)
//   2 API version 1: built against the usvbench before the named diagnostic channels
//   3 no registration function
//   4 no version symbol
//   5 a duplicate type name (binn_ntsm)
//   6 a symbol the executable does not have (dlopen RTLD_NOW refuses it)
//   7 refuses to register on MPI rank 1 (OMPI_COMM_WORLD_RANK), loads elsewhere
//   8 the reserved controller type name "python" (the Python adapter's)
#include <cstdlib>
#include <cstring>

#include "cli/plugin_api.hpp"
#include "los_pid.hpp"

#if PLUGIN_VARIANT == 6
extern "C" int usvbench_no_such_function_anywhere(int);
#endif

#if PLUGIN_VARIANT == 2
extern "C" __attribute__((visibility("default"))) const int usvbench_plugin_api_version = 1;
#elif PLUGIN_VARIANT != 4
extern "C" __attribute__((visibility("default"))) const int usvbench_plugin_api_version = usv::kPluginApiVersion;
#endif

#if PLUGIN_VARIANT != 3
extern "C" __attribute__((visibility("default"))) int usvbench_plugin_register(usv::PluginRegistrar& r, int) {
#if PLUGIN_VARIANT == 5
  r.add_controller("binn_ntsm", "a second binn_ntsm", los_pid::make);
#elif PLUGIN_VARIANT == 6
  if (usvbench_no_such_function_anywhere(1) == 0) return 1;
#elif PLUGIN_VARIANT == 8
  r.add_controller("python", "claims the Python adapter's name", los_pid::make);
#elif PLUGIN_VARIANT == 7
  const char* rank = std::getenv("OMPI_COMM_WORLD_RANK");
  if (rank && std::strcmp(rank, "1") == 0) return 7;
#endif
  r.add_controller("test_pd", "test plug-in: los_pid under another name", los_pid::make);
  return 0;
}
#endif
