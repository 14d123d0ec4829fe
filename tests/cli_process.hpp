// Background usvbench processes for the end-to-end tests (cli_hardening_test.cpp,
// figures_test.cpp): start one, wait for it or for a condition, look for
// temporaries, and a small sweep file.
#pragma once

#include "test_paths.hpp"
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "cli_fixture.hpp"
#include "test_util.hpp"

extern "C" char** environ;

namespace usv::clitest {

// Starts usvbench in the background (stdout/stderr to files); returns its PID.
inline pid_t spawn_usvbench(const std::vector<std::string>& args, const fs::path& out, const fs::path& err) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> all = {USVBENCH_BINARY};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_s = {"CI=1"};
  for (char** e = environ; *e; ++e) env_s.push_back(*e);
  std::vector<char*> envp;
  for (auto& e : env_s) envp.push_back(e.data());
  envp.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, USVBENCH_BINARY, &fa, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  return rc == 0 ? pid : -1;
}

// Exit code, -signal if killed by a signal, -1000 on timeout (the process is killed).
inline int wait_for(pid_t pid, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    int st = 0;
    const pid_t r = ::waitpid(pid, &st, WNOHANG);
    if (r == pid) return WIFEXITED(st) ? WEXITSTATUS(st) : -WTERMSIG(st);
    if (std::chrono::steady_clock::now() > end) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &st, 0);
      return -1000;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

inline bool wait_until(const std::function<bool()>& cond, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    if (cond()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return cond();
}

inline bool has_temporary(const fs::path& dir) {
  if (!fs::exists(dir)) return false;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp") != std::string::npos) return true;
  return false;
}

// A sweep of 2 configurations, 1 s runs.
inline std::string tiny_sweep(const fs::path& dir, long runs, double t_final) {
  json s = test::paper_scenario("paper_straight");
  s["simulation"]["t_final"] = t_final;
  json sw = {{"base", s},
             {"runs", runs},
             {"seed", 1},
             {"configurations", json::array({json{{"name", "binn"}}, json{{"name", "smc"}, {"controller", {{"type", "smc"}}}}})},
             {"variables", json::array({json{{"key", "initial.eta.0"}, {"distribution", "uniform"}, {"low", -70}, {"high", -30}}})}};
  const fs::path p = dir / ("sweep_" + std::to_string(runs) + ".json");
  write_text(p, sw.dump(2));
  return p.string();
}

}  // namespace usv::clitest
