#include "benchmarks/bench_instructions.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include <fcntl.h>
#include <unistd.h>

#include "core/interrupt.hpp"
#include "core/io.hpp"
#include "core/process.hpp"
#include "experiments/sim/scenario.hpp"

namespace usv {

namespace fs = std::filesystem;

namespace {

// A private folder under the system's temporary folder, removed with its contents
// when this goes out of scope (also while an Interrupted unwinds).
class TempFolder {
 public:
  TempFolder() {
    std::string pattern = (fs::temp_directory_path() / "usvbench_callgrind.XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw_io_error("cannot create", pattern, errno);
    path_ = pattern;
    slot_ = register_temporary(path_);
  }
  ~TempFolder() {
    unregister_temporary(slot_);
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int slot_ = -1;
};

// stdout goes to /dev/null while this lives (the child's "ok: ..." line would
// otherwise interleave with bench's own report).
class QuietStdout {
 public:
  QuietStdout() {
    std::fflush(stdout);
    saved_ = ::dup(STDOUT_FILENO);
    const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (saved_ >= 0 && null >= 0) ::dup2(null, STDOUT_FILENO);
    if (null >= 0) ::close(null);
  }
  ~QuietStdout() {
    if (saved_ < 0) return;
    ::dup2(saved_, STDOUT_FILENO);
    ::close(saved_);
  }
  QuietStdout(const QuietStdout&) = delete;
  QuietStdout& operator=(const QuietStdout&) = delete;

 private:
  int saved_ = -1;
};

void write_text(const std::string& path, const std::string& text) {
  std::FILE* f = open_for_writing(path);
  write_all(f, text, path);
  close_file(f, path, false);
}

long long total_ir(const std::string& valgrind, const std::string& exe, const std::string& scenario,
                   const std::string& work, double horizon, int k) {
  const std::string out = work + "/callgrind." + std::to_string(k) + ".out";
  char num[64];
  std::snprintf(num, sizeof num, "%.17g", horizon);
  const std::vector<std::string> argv = {valgrind, "--tool=callgrind", "-q", "--callgrind-out-file=" + out, exe,
                                         "simulate", scenario, "--out", work + "/run" + std::to_string(k),
                                         "--progress", "never", "--set", std::string("simulation.t_final=") + num};
  std::string err;
  ProgramExit e;
  {
    const QuietStdout quiet;
    e = run_program(argv, &err);
  }
  throw_if_interrupted();
  if (!e.ok()) throw std::runtime_error("`" + quote_argv(argv) + "` " + e.describe() + (err.empty() ? "" : ": " + err));
  return callgrind_total(out);
}

}  // namespace

std::string find_valgrind() {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  std::string d;
  while (std::getline(dirs, d, ':')) {
    if (d.empty()) continue;
    const std::string p = d + "/valgrind";
    if (::access(p.c_str(), X_OK) == 0) return p;
  }
  return "";
}

long long callgrind_total(const std::string& callgrind_out) {
  std::ifstream in(callgrind_out);
  std::string line;
  while (std::getline(in, line))
    for (const char* key : {"summary:", "totals:"})
      if (line.rfind(key, 0) == 0) {
        std::istringstream v(line.substr(std::string(key).size()));
        long long ir = -1;
        if (v >> ir && ir >= 0) return ir;
      }
  throw std::runtime_error("callgrind output " + callgrind_out + ": no summary or totals line");
}

double instructions_per_derivative(long long ir_t1, long long ir_t2, const InstructionOptions& opt) {
  const double steps = std::round((opt.t2 - opt.t1) / opt.dt);
  if (!(steps >= 1)) throw std::invalid_argument("instructions: t2 - t1 must be at least one step");
  return static_cast<double>(ir_t2 - ir_t1) / (4.0 * steps);
}

double count_derivative_instructions(const std::string& valgrind, const std::string& usvbench_exe,
                                     const BenchConfig& config, const InstructionOptions& opt) {
  const TempFolder work;
  json s = bench_scenario_json(config, paper_scenario_json("paper_straight"));
  s["simulation"]["integrator"] = "rk4";
  s["simulation"]["dt"] = opt.dt;
  s["simulation"]["output_interval"] = opt.t1;  // two or three rows: file output adds almost nothing
  const std::string scenario = work.path() + "/scenario.json";
  write_text(scenario, s.dump(2) + "\n");
  const long long a = total_ir(valgrind, usvbench_exe, scenario, work.path(), opt.t1, 1);
  const long long b = total_ir(valgrind, usvbench_exe, scenario, work.path(), opt.t2, 2);
  return instructions_per_derivative(a, b, opt);
}

DerivativeInstructions count_c10_instructions(const std::string& usvbench_exe, const InstructionOptions& opt) {
  DerivativeInstructions r;
  const std::string valgrind = find_valgrind();
  if (valgrind.empty()) {
    r.note = "valgrind not installed: apt-get install -y valgrind";
    return r;
  }
  try {
    r.binn = count_derivative_instructions(valgrind, usvbench_exe, {"binn_ntsm", "binn", "neso"}, opt);
    r.exact = count_derivative_instructions(valgrind, usvbench_exe, {"ntsm", "exact", "neso"}, opt);
    r.filtered = count_derivative_instructions(valgrind, usvbench_exe, {"binn_ntsm", "filtered", "neso"}, opt);
    r.measured = true;
  } catch (const Interrupted&) {
    throw;
  } catch (const std::exception& e) {
    r = DerivativeInstructions{};
    r.note = std::string("callgrind failed: ") + e.what();
  }
  return r;
}

}  // namespace usv
