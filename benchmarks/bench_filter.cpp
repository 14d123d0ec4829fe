// The checks of `usvbench bench`'s pass-through flags and its --filter
// (benchmarks/bench_runner.hpp). Google Benchmark's Initialize ends the process
// with exit 0 on a bad --benchmark_format or --benchmark_time_unit, and its
// regex engine backtracks exponentially on patterns such as ^((a+)+)+@$; so the
// flags are checked here first, and --filter is matched against the benchmark
// names in a child process killed after kFilterSeconds.
#include <benchmark/benchmark.h>

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <chrono>
#include <regex>
#include <sstream>

#include "benchmarks/bench_runner.hpp"

namespace usv::bench {

namespace {

constexpr double kFilterSeconds = 10;  // listing the benchmarks and matching the filter, on a loaded machine

const char* const kBool[] = {"true", "false", "1", "0", "yes", "no", "y", "n", "t", "f", "on", "off"};

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool is_bool(const std::string& v) {
  for (const char* b : kBool)
    if (lower(v) == b) return true;
  return false;
}

bool is_number(const std::string& v) {
  if (v.empty()) return false;
  std::size_t used = 0;
  try {
    (void)std::stod(v, &used);
  } catch (const std::exception&) {
    return false;
  }
  return used == v.size();
}

}  // namespace

std::string shown(const std::string& v) { return v.size() <= 200 ? v : v.substr(0, 200) + "...(" + std::to_string(v.size()) + " characters)"; }

bool truthy(const std::string& v) {
  const std::string l = lower(v);
  return l == "true" || l == "1" || l == "yes" || l == "y" || l == "t" || l == "on";
}

void check_pass_through(const std::string& a) {
  if (a.rfind("--benchmark_", 0) != 0)
    throw InputError("bench: unknown argument \"" + shown(a) + "\" (only --benchmark_* flags are passed through)");
  for (const char* r : {"--benchmark_out", "--benchmark_filter", "--benchmark_repetitions"})
    if (a.rfind(r, 0) == 0)
      throw InputError("bench: " + shown(a) + " is set by usvbench bench itself (use --out, --filter, --repetitions)");
  const auto eq = a.find('=');
  const std::string name = a.substr(0, eq), value = eq == std::string::npos ? "" : a.substr(eq + 1);
  auto bad = [&](const std::string& want) {
    throw InputError("bench: " + name + ": must be " + want + " (got \"" + shown(value) + "\")");
  };
  if (name == "--benchmark_list_tests" || name == "--benchmark_enable_random_interleaving" ||
      name == "--benchmark_report_aggregates_only" || name == "--benchmark_display_aggregates_only" ||
      name == "--benchmark_counters_tabular") {
    if (eq != std::string::npos && !is_bool(value)) bad("true or false");
  } else if (name == "--benchmark_min_time" || name == "--benchmark_min_warmup_time") {
    if (!is_number(value) || !(std::stod(value) >= 0)) bad("a number of seconds >= 0");
  } else if (name == "--benchmark_format") {
    if (value != "console" && value != "json" && value != "csv") bad("console, json or csv");
  } else if (name == "--benchmark_time_unit") {
    if (value != "ns" && value != "us" && value != "ms" && value != "s") bad("ns, us, ms or s");
  } else if (name == "--benchmark_color") {
    if (value != "auto" && !is_bool(value)) bad("auto, true or false");
  } else if (name == "--benchmark_context") {
    if (value.find('=') == std::string::npos) bad("key=value[,key=value...]");
  } else if (name != "--benchmark_perf_counters") {
    throw InputError("bench: unknown flag " + shown(name) +
                     " (Google Benchmark's flags: --benchmark_list_tests, --benchmark_min_time, "
                     "--benchmark_min_warmup_time, --benchmark_enable_random_interleaving, "
                     "--benchmark_report_aggregates_only, --benchmark_display_aggregates_only, --benchmark_format, "
                     "--benchmark_color, --benchmark_counters_tabular, --benchmark_context, --benchmark_time_unit, "
                     "--benchmark_perf_counters)");
  }
}

std::string ere_literal(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (std::string(".[]{}()\\*+?^$|").find(c) != std::string::npos) o += '\\';
    o += c;
  }
  return o;
}

std::vector<std::string> matching_benchmarks(const std::string& filter) {
  // As Google Benchmark reads it: "" and "all" select everything, a leading '-' negates.
  std::string spec = filter.empty() || filter == "all" ? "." : filter;
  const bool negative = spec[0] == '-';
  if (negative) spec.erase(0, 1);
  try {
    std::regex check(spec, std::regex::extended | std::regex::nosubs);
  } catch (const std::regex_error& e) {
    throw InputError("bench: --filter \"" + shown(filter) + "\": not a valid (POSIX extended) regex: " + e.what());
  }
  int fd[2];
  if (::pipe(fd) != 0) throw std::runtime_error("bench: pipe failed");
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("bench: fork failed");
  if (pid == 0) {  // the child: every instance name, then the matching ones to the pipe
    ::close(fd[0]);
    std::ostringstream names;
    benchmark::ConsoleReporter rep;
    rep.SetOutputStream(&names);
    rep.SetErrorStream(&names);
    std::string prog = "usvbench bench", list = "--benchmark_list_tests=true";
    char* argv[] = {prog.data(), list.data(), nullptr};
    int argc = 2;
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks(&rep, ".");
    const std::regex re(spec, std::regex::extended | std::regex::nosubs);
    std::istringstream in(names.str());
    std::string out;
    for (std::string line; std::getline(in, line);)
      if (!line.empty() && std::regex_search(line, re) != negative) out += line + "\n";
    for (std::size_t done = 0; done < out.size();) {
      const ssize_t w = ::write(fd[1], out.data() + done, out.size() - done);
      if (w <= 0) ::_exit(1);
      done += static_cast<std::size_t>(w);
    }
    ::_exit(0);
  }
  ::close(fd[1]);
  std::string text;
  const auto t0 = std::chrono::steady_clock::now();
  bool timed_out = false;
  for (char buf[4096];;) {
    const double left = kFilterSeconds - std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (left <= 0) {
      timed_out = true;
      break;
    }
    pollfd p{fd[0], POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left * 1000) + 1) <= 0) continue;
    const ssize_t r = ::read(fd[0], buf, sizeof buf);
    if (r <= 0) break;
    text.append(buf, static_cast<std::size_t>(r));
  }
  ::close(fd[0]);
  if (timed_out) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (timed_out)
    throw InputError("bench: --filter \"" + shown(filter) + "\": matching took more than " +
                     std::to_string(static_cast<int>(kFilterSeconds)) +
                     " s (a nested repetition such as (a+)+ backtracks exponentially); simplify the regex");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw InputError("bench: --filter \"" + shown(filter) + "\": the regex engine failed on it (too complex?)");
  std::vector<std::string> names;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) names.push_back(line);
  return names;
}

}  // namespace usv::bench
