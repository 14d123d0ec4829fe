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

// Loads the plug-ins of the leading `--plugin PATH` / `--plugin=PATH` options
// of argv (usvbench-mpi: every rank, before a command that runs on rank 0
// only); 0, or 2 with the refusal in *message. A plug-in loaded by an earlier
// call in this process (this one, an earlier run() of the Python module) is
// not loaded again by run(); the same file twice on one command line is a
// duplicate.
int preload_plugins(int argc, char** argv, std::string* message);

}  // namespace usv::cli
