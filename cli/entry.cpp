// The usvbench command line as a function (cli/entry.hpp): registers the
// subcommands, parses, runs the parsed one and maps its errors to the exit
// codes (cli/commands.hpp, README.md). usvbench's main() (cli/main.cpp) and
// usvbench-mpi's (experiments/exec/mpi/mpi_main.cpp) call it.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/commands.hpp"
#include "cli/entry.hpp"
#include "core/data_dir.hpp"
#include "core/interrupt.hpp"
#include "core/io.hpp"
#include "core/params.hpp"
#include "experiments/io/output_lock.hpp"
#include "experiments/io/progress.hpp"

using namespace usv::cli;

int usv::cli::run(int argc, char** argv) {
  CLI::App app{"usvbench: trajectory-tracking control of underactuated surface vessels"};
  app.require_subcommand(1);
  app.set_version_flag("--version", kVersion);
  std::string progress_opt = "auto";

  // In the order of `usvbench --help`.
  std::vector<CommandPtr> commands;
  commands.push_back(setup_list(app));
  commands.push_back(setup_simulate(app, progress_opt));
  commands.push_back(setup_defaults(app));
  commands.push_back(setup_reproduce(app, progress_opt));
  commands.push_back(setup_montecarlo(app, progress_opt));
  commands.push_back(setup_merge(app));
  commands.push_back(setup_tune(app, progress_opt));
  commands.push_back(setup_bench(app));
  commands.push_back(setup_compare(app, progress_opt));
  commands.push_back(setup_benchmark(app, progress_opt));
  commands.push_back(setup_figures(app));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::fprintf(stderr, "usvbench: error: %s\nRun with --help for more information.\n", capped(e.what()).c_str());
    return kExitBadInput;
  }

  usv::install_interrupt_handlers();
  try {
    usv::set_progress_mode(usv::parse_progress_mode(progress_opt));
    usv::check_data_dir_override();  // a bad USVBENCH_DATA_DIR stops every command before it writes
    for (const auto& c : commands)  // exactly one subcommand is parsed (require_subcommand(1))
      if (c->parsed()) return c->run();
  } catch (const usv::Interrupted& e) {
    std::fprintf(stderr, "usvbench: %s; temporaries removed\n", e.what());
    return e.exit_code();
  } catch (const usv::OutputFolderBusy& e) {
    std::fprintf(stderr, "usvbench: error: %s\n", e.what());
    return kExitBusy;
  } catch (const usv::InputError& e) {
    std::fprintf(stderr, "usvbench: error: %s\n", capped(e.what()).c_str());
    return kExitBadInput;
  } catch (const usv::IoError& e) {
    std::fprintf(stderr, "usvbench: I/O error: %s\n", usv::printable(e.what()).c_str());
    return kExitIo;
  } catch (const std::exception& e) {
    if (const int sig = usv::interrupt_signal()) {  // a worker stopped on the signal and reported it as a failure
      std::fprintf(stderr, "usvbench: interrupted (%s)\n", usv::printable(e.what()).c_str());
      return 128 + sig;
    }
    std::fprintf(stderr, "usvbench: failure: %s\n", usv::printable(e.what()).c_str());
    return kExitFailure;
  }
  return kExitFailure;
}
