#include "core/process.hpp"

#include "core/interrupt.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <time.h>

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

extern char** environ;

namespace usv {

std::string ProgramExit::describe() const {
  if (exited) return "exit status " + std::to_string(exit_code);
  const char* name = ::strsignal(signal);
  return "killed by signal " + std::to_string(signal) + (name ? std::string(" (") + name + ")" : std::string());
}

std::string quote_argv(const std::vector<std::string>& argv) {
  std::string out;
  for (const auto& a : argv) {
    if (!out.empty()) out += ' ';
    const bool plain = !a.empty() && a.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                                         "0123456789_-./=:+,@%") == std::string::npos;
    if (plain) {
      out += a;
      continue;
    }
    out += '\'';
    for (char c : a) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    out += '\'';
  }
  return out;
}

ProgramExit run_program(const std::vector<std::string>& argv) {
  if (argv.empty() || argv[0].empty()) throw std::runtime_error("run_program: no program given");
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  // The child gets a process group of its own, so a Ctrl-C at the terminal reaches
  // usvbench alone (which stops after the child and keeps the results), not the
  // plotting script (no Python traceback, no half-drawn figure left to explain).
  posix_spawnattr_t attr;
  ::posix_spawnattr_init(&attr);
  ::posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  ::posix_spawnattr_setpgroup(&attr, 0);
  const int rc = ::posix_spawn(&pid, argv[0].c_str(), nullptr, &attr, args.data(), environ);
  ::posix_spawnattr_destroy(&attr);
  if (rc != 0)
    throw std::runtime_error("cannot start `" + quote_argv(argv) + "`: " + std::strerror(rc));
  // Polled, so that a SIGINT/SIGTERM that reached usvbench (core/interrupt.hpp)
  // stops the child too, by a SIGTERM to its process group: nothing is left
  // drawing into the folder after usvbench has exited.
  int status = 0;
  bool stopped = false;
  for (;;) {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    if (r < 0 && errno != EINTR)
      throw std::runtime_error("waiting for `" + quote_argv(argv) + "`: " + std::strerror(errno));
    if (!stopped && interrupted()) {
      ::kill(-pid, SIGTERM);
      stopped = true;
    }
    const struct timespec pause = {0, 10 * 1000 * 1000};  // 10 ms
    ::nanosleep(&pause, nullptr);
  }
  ProgramExit e;
  if (WIFEXITED(status)) {
    e.exited = true;
    e.exit_code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    e.signal = WTERMSIG(status);
  }
  return e;
}

void run_program_checked(const std::vector<std::string>& argv, const std::string& what) {
  const ProgramExit e = run_program(argv);
  if (!e.ok()) throw std::runtime_error(what + ": `" + quote_argv(argv) + "` failed with " + e.describe());
}

}  // namespace usv
