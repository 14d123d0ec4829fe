// los_pid as a plug-in: `usvbench --plugin liblos_pid_plugin.so simulate ...`.
#include "cli/plugin_api.hpp"
#include "los_pid.hpp"

USVBENCH_PLUGIN(r) {
  r.add_controller(los_pid::kName, los_pid::kDescription, los_pid::make);
  return 0;
}
