// los_pid in a program of its own: registers the controller, then runs the
// usvbench command line, so `./los_usvbench simulate ...` has every subcommand.
#include <cstdio>

#include "cli/entry.hpp"
#include "core/params.hpp"
#include "los_pid.hpp"

int main(int argc, char** argv) {
  try {
    usv::register_controller(los_pid::kName, los_pid::kDescription, los_pid::make, "los_usvbench");
  } catch (const usv::InputError& e) {
    std::fprintf(stderr, "los_usvbench: %s\n", e.what());
    return 2;
  }
  return usv::cli::run(argc, argv);
}
