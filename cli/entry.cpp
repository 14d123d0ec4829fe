// The usvbench command line as a function (cli/entry.hpp): registers the
// subcommands, parses, runs the parsed one and maps its errors to the exit
// codes (cli/commands.hpp, README.md). usvbench's main() (cli/main.cpp) and
// usvbench-mpi's (experiments/exec/mpi/mpi_main.cpp) call it.
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/commands.hpp"
#include "cli/entry.hpp"
#include "cli/plugins.hpp"
#include "core/data_dir.hpp"
#include "core/interrupt.hpp"
#include "core/io.hpp"
#include "core/params.hpp"
#include "experiments/io/output_lock.hpp"
#include "experiments/io/progress.hpp"

using namespace usv::cli;

int usv::cli::run(int argc, char** argv) { return run(argc, argv, nullptr); }

int usv::cli::preload_plugins(int argc, char** argv, std::string* message) {
  try {
    const std::size_t earlier = loaded_plugins().size();
    for (int i = 1; i < argc && std::strncmp(argv[i], "--plugin", 8) == 0; ++i) {
      std::string path;
      if (std::strcmp(argv[i], "--plugin") == 0 && i + 1 < argc)
        path = argv[++i];
      else if (std::strncmp(argv[i], "--plugin=", 9) == 0)
        path = argv[i] + 9;
      else
        break;  // not a --plugin option, or one without its path: run() reports it
      if (!loaded_before(path, earlier)) load_plugin(path);
    }
  } catch (const usv::InputError& e) {
    if (message) *message = capped(e.what());
    return kExitBadInput;
  }
  return 0;
}

int usv::cli::run(int argc, char** argv, std::string* message) {
  // A failure's line: on stderr as "usvbench: <prefix><text><suffix>", or its text into *message.
  const auto report = [message](const char* prefix, const std::string& text, const char* suffix = "") {
    if (message)
      *message = text;
    else
      std::fprintf(stderr, "usvbench: %s%s%s\n", prefix, text.c_str(), suffix);
  };
  CLI::App app{"usvbench: trajectory-tracking control of underactuated surface vessels"};
  app.require_subcommand(1);
  app.set_version_flag("--version", kVersion);
  std::string progress_opt = "auto";
  std::vector<std::string> plugin_paths;
  app.add_option("--plugin", plugin_paths,
                 "Load a plug-in (a shared object, docs/extending.md) before the subcommand; may be repeated")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->type_name("PATH.so");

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
  commands.push_back(setup_compare(app));
  commands.push_back(setup_benchmark(app, progress_opt));
  commands.push_back(setup_figures(app));
  commands.push_back(setup_check_plugin(app));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    report("error: ", capped(e.what()), "\nRun with --help for more information.");
    return kExitBadInput;
  }

  usv::install_interrupt_handlers();
  try {
    usv::set_progress_mode(usv::parse_progress_mode(progress_opt));
    usv::check_data_dir_override();  // a bad USVBENCH_DATA_DIR stops every command before it writes
    const std::size_t earlier = loaded_plugins().size();
    for (const auto& p : plugin_paths)  // before the command reads a scenario
      if (!loaded_before(p, earlier)) load_plugin(p);
    for (const auto& c : commands)  // exactly one subcommand is parsed (require_subcommand(1))
      if (c->parsed()) return c->run();
  } catch (const usv::Interrupted& e) {
    report("", e.what(), "; temporaries removed");
    return e.exit_code();
  } catch (const usv::OutputFolderBusy& e) {
    report("error: ", e.what());
    return kExitBusy;
  } catch (const usv::InputError& e) {
    report("error: ", capped(e.what()));
    return kExitBadInput;
  } catch (const usv::IoError& e) {
    report("I/O error: ", usv::printable(e.what()));
    return kExitIo;
  } catch (const std::exception& e) {
    if (const int sig = usv::interrupt_signal()) {  // a worker stopped on the signal and reported it as a failure
      report("interrupted (", usv::printable(e.what()), ")");
      return 128 + sig;
    }
    report("failure: ", usv::printable(e.what()));
    return kExitFailure;
  }
  return kExitFailure;
}
