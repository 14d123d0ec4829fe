// The usvbench command line as a function: `usv::cli::run(argc, argv)` does
// what the usvbench executable does with those arguments (argv[0] is the
// program name) and returns its exit code (cli/commands.hpp). It installs the
// SIGINT/SIGTERM handlers of core/interrupt.hpp. Library target usvbench_cli.
#pragma once

#include <string>

namespace usv::cli {

int run(int argc, char** argv);
// The same, with the message of a failure (bad input, I/O, interrupt, ...: the
// text the CLI prints after "usvbench: error: " and the like) stored in
// *message instead of printed, when message is not null (the Python module
// raises it). Left empty on success.
int run(int argc, char** argv, std::string* message);

}  // namespace usv::cli
