// The usvbench command line as a function: `usv::cli::run(argc, argv)` does
// what the usvbench executable does with those arguments (argv[0] is the
// program name) and returns its exit code (cli/commands.hpp). It installs the
// SIGINT/SIGTERM handlers of core/interrupt.hpp. Library target usvbench_cli.
#pragma once

namespace usv::cli {

int run(int argc, char** argv);

}  // namespace usv::cli
