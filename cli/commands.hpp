// The usvbench subcommands (cli/entry.cpp registers them and maps errors to exit codes).
// Each setup_*(app, ...) adds one subcommand with its options to `app` and returns
// the Command that holds the option values; after app.parse(), main() calls run()
// on the one command whose subcommand was parsed. Registration order is the order
// of `usvbench --help`.
//   commands_run.cpp    list, simulate, defaults, reproduce
//   commands_sweep.cpp  montecarlo, merge
//   commands_tune.cpp   tune
//   commands_bench.cpp  bench
//   commands_benchmark.cpp benchmark, compare (retired: the message only)
//   commands_figures.cpp figures
//   commands_plugin.cpp check-plugin
//   options.cpp         checks of numeric options
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

namespace usv::cli {

// Exit codes (README.md): 0 success, 1 other failure, 2 bad input or usage, 3 a run
// diverged, 4 sweep incomplete (--stop-after; finish with --resume), 5 output
// folder busy (another usvbench writes there), 6 I/O error (disk full, ...),
// 130 / 143 interrupted by SIGINT / SIGTERM (temporaries removed).
inline constexpr int kExitOk = 0, kExitFailure = 1, kExitBadInput = 2, kExitDiverged = 3, kExitIncomplete = 4,
                     kExitBusy = 5, kExitIo = 6;

// The version `usvbench --version` prints (also an item of check_same_setup).
inline constexpr const char* kVersion = "usvbench 0.1.0";

// The help of the --progress option that simulate, reproduce, montecarlo, tune and benchmark share.
inline constexpr const char* kProgressHelp =
    "auto (bar on a terminal, else a status line every 30 s), always (bar) or never";

// Checks of numeric options, with the one message form of core/params.hpp
// (parse_long, parse_seed), e.g. `--keep: must be an integer in [0, 1000000000]
// (got "-1")`; main() prints it as a usage error (exit 2). cli/options.cpp.
CLI::Validator integer_in(long lo, long hi);
CLI::Validator seed_value();     // 0 .. 2^64 - 1, the parser of sweep and tune files
CLI::Validator positive_real();  // a finite number > 0

// `s` with every run of more than 200 characters without a space shortened to its
// first 200 and "...(N bytes)": main() prints every error message through it, so
// that a 100 KB --set value or key is not echoed whole (cli/options.cpp).
std::string capped(const std::string& s);

// One subcommand: its CLI11 node and the values its options are bound to.
class Command {
 public:
  virtual ~Command() = default;
  bool parsed() const { return sub != nullptr && sub->parsed(); }
  // The option appeared on the command line (even with an empty value).
  bool given(const char* option) const { return sub != nullptr && sub->count(option) > 0; }
  // Runs the parsed subcommand; returns the exit code or throws (main() maps the exception).
  virtual int run() = 0;

  CLI::App* sub = nullptr;
};
using CommandPtr = std::unique_ptr<Command>;

// Under usvbench-mpi, every rank must run the same set-up: the command, its
// options (but --threads, --out, --progress), the bytes of `files`, the
// `resolved` items (name, digest of what the inputs resolve to), the version,
// the executable and the plug-ins. Called once the inputs are loaded and
// checked and before anything is written; a difference is an InputError (exit
// 2) naming the rank and the item, on every rank (cli/setup_check.cpp,
// TaskDistributor::check_same_setup). One process: nothing to compare.
void check_same_setup(const Command& c, int threads, const std::vector<std::string>& files,
                      const std::vector<std::pair<std::string, std::string>>& resolved);
// FNV-1a 64 of `text` in hex: the value of a resolved item.
std::string digest(const std::string& text);

// `progress` is the one value every --progress option writes to (main() applies it
// before run()).
CommandPtr setup_list(CLI::App& app);
CommandPtr setup_simulate(CLI::App& app, std::string& progress);
CommandPtr setup_defaults(CLI::App& app);
CommandPtr setup_reproduce(CLI::App& app, std::string& progress);
CommandPtr setup_montecarlo(CLI::App& app, std::string& progress);
CommandPtr setup_merge(CLI::App& app);
CommandPtr setup_tune(CLI::App& app, std::string& progress);
CommandPtr setup_bench(CLI::App& app);
CommandPtr setup_compare(CLI::App& app);
CommandPtr setup_benchmark(CLI::App& app, std::string& progress);
CommandPtr setup_figures(CLI::App& app);
CommandPtr setup_check_plugin(CLI::App& app);

}  // namespace usv::cli
