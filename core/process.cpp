#include "core/process.hpp"

#include "core/interrupt.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <fcntl.h>
#include <poll.h>
#include <time.h>
#include <unistd.h>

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

ProgramExit run_program(const std::vector<std::string>& argv, std::string* stderr_tail) {
  if (argv.empty() || argv[0].empty()) throw std::runtime_error("run_program: no program given");
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  int pipe_fd[2] = {-1, -1};
  posix_spawn_file_actions_t fa;
  ::posix_spawn_file_actions_init(&fa);
  if (stderr_tail) {
    if (::pipe2(pipe_fd, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
    ::posix_spawn_file_actions_adddup2(&fa, pipe_fd[1], 2);  // dup2 clears O_CLOEXEC on fd 2
  }
  pid_t pid = 0;
  // The child gets a process group of its own, so a Ctrl-C at the terminal reaches
  // usvbench alone (which stops after the child and keeps the results), not the
  // plotting script (no Python traceback, no half-drawn figure left to explain).
  posix_spawnattr_t attr;
  ::posix_spawnattr_init(&attr);
  ::posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  ::posix_spawnattr_setpgroup(&attr, 0);
  const int rc = ::posix_spawn(&pid, argv[0].c_str(), &fa, &attr, args.data(), environ);
  ::posix_spawnattr_destroy(&attr);
  ::posix_spawn_file_actions_destroy(&fa);
  if (pipe_fd[1] >= 0) ::close(pipe_fd[1]);
  if (rc != 0) {
    if (pipe_fd[0] >= 0) ::close(pipe_fd[0]);
    throw std::runtime_error("cannot start `" + quote_argv(argv) + "`: " + std::strerror(rc));
  }
  // Polled, so that a SIGINT/SIGTERM that reached usvbench (core/interrupt.hpp)
  // stops the child too, by a SIGTERM to its process group: nothing is left
  // drawing into the folder after usvbench has exited. The child's stderr, when
  // captured, is drained meanwhile (its last kStderrTail bytes kept).
  constexpr std::size_t kStderrTail = 8192;
  // Waits up to timeout_ms for output; true if some was read.
  auto drain = [&](int timeout_ms) {
    if (pipe_fd[0] < 0) {
      const struct timespec pause = {0, timeout_ms * 1000L * 1000L};
      ::nanosleep(&pause, nullptr);
      return false;
    }
    struct pollfd p = {pipe_fd[0], POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) <= 0) return false;
    char buf[4096];
    const ssize_t n = ::read(pipe_fd[0], buf, sizeof buf);
    if (n > 0) {
      stderr_tail->append(buf, static_cast<std::size_t>(n));
      if (stderr_tail->size() > kStderrTail) stderr_tail->erase(0, stderr_tail->size() - kStderrTail);
      return true;
    }
    if (n == 0) {  // the child closed its stderr: wait without the pipe
      ::close(pipe_fd[0]);
      pipe_fd[0] = -1;
    }
    return false;
  };
  int status = 0;
  bool stopped = false;
  for (;;) {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    if (r < 0 && errno != EINTR) {
      if (pipe_fd[0] >= 0) ::close(pipe_fd[0]);
      throw std::runtime_error("waiting for `" + quote_argv(argv) + "`: " + std::strerror(errno));
    }
    if (!stopped && interrupted()) {
      ::kill(-pid, SIGTERM);
      stopped = true;
    }
    drain(10);
  }
  while (drain(0)) {
  }  // what the child wrote just before it ended (a grandchild holding the pipe is not waited for)
  if (pipe_fd[0] >= 0) ::close(pipe_fd[0]);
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
