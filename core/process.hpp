// Starting an external program safely: the program and its arguments are an
// argument vector handed to posix_spawn (PATH is not searched, no shell is
// involved), so no character of an argument (quotes, spaces, $(...), `...`,
// newlines, ;) is ever interpreted. Used for the figure scripts of
// `usvbench reproduce` and `usvbench montecarlo`.
#pragma once

#include <string>
#include <vector>

namespace usv {

// How a child process ended.
struct ProgramExit {
  bool exited = false;  // ended normally: exit_code is its status
  int exit_code = -1;
  int signal = 0;       // killed by this signal (exited false)
  bool ok() const { return exited && exit_code == 0; }
  std::string describe() const;  // "exit status 3", "killed by signal 9 (Killed)"
};

// Runs argv[0] (an absolute or relative path, not looked up in PATH) with
// arguments argv[1..], stdin/stdout/stderr inherited, and waits for it.
// Throws std::runtime_error if it cannot be started (missing, not executable)
// or argv is empty.
// With stderr_tail, the child's stderr goes to a pipe instead and its last 8 KiB
// end up in *stderr_tail (the plotting scripts write their reason there).
ProgramExit run_program(const std::vector<std::string>& argv, std::string* stderr_tail = nullptr);

// As run_program, and throws std::runtime_error("<what>: `argv...` <exit>") unless it exits with 0.
void run_program_checked(const std::vector<std::string>& argv, const std::string& what);

// argv quoted for a message (each argument in single quotes when it needs it); never executed.
std::string quote_argv(const std::vector<std::string>& argv);

}  // namespace usv
