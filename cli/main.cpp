// usvbench: one executable, one subcommand per capability (cli/commands.hpp,
// cli/entry.cpp).
#include "cli/entry.hpp"

int main(int argc, char** argv) { return usv::cli::run(argc, argv); }
