#include "benchmarks/bench_runner.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>

#include "analysis/report.hpp"
#include "core/interrupt.hpp"
#include "experiments/io/figures.hpp"
#include "bench_build_info.hpp"
#include "benchmarks/bench_claim.hpp"
#include "benchmarks/bench_instructions.hpp"
#include "experiments/io/output_dir.hpp"
#include "experiments/sim/scenario.hpp"


namespace usv::bench {

namespace {

namespace fs = std::filesystem;

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) {
        std::string v = line.substr(colon + 1);
        v.erase(0, v.find_first_not_of(" \t"));
        return v;
      }
    }
  }
  return "unknown";
}

}  // namespace

std::map<std::string, std::string> build_context() {
  return {{"cpu_model", cpu_model()},
          {"usvbench_build_type", USVBENCH_BUILD_TYPE},
          {"compiler", USVBENCH_COMPILER},
          {"compiler_flags", USVBENCH_CXX_FLAGS},
          {"git_commit", USVBENCH_GIT_COMMIT},
          {"timing_note",
           "shared machine: wall and CPU times vary with other load; instruction counts "
           "(scripts/instructions.sh, callgrind) are the stable figure"}};
}

// Google Benchmark writes NaN (e.g. the cv of a counter that is 0 in every
// repetition) and infinities as bare literals, which is not JSON: make them null.
std::string sanitize_benchmark_json(const std::string& text) {
  static const std::regex bad(R"((:\s*)-?(NaN|nan|Infinity|inf)\b)");
  return std::regex_replace(text, bad, "$1null");
}

int run_bench(const BenchOptions& opt) {
  if (opt.out.empty()) throw InputError("bench: --out DIR is required");
  if (opt.repetitions < 1) throw InputError("bench: --repetitions must be >= 1");
  for (const auto& a : opt.benchmark_args) {
    if (a.rfind("--benchmark_", 0) != 0)
      throw InputError("bench: unknown argument \"" + a + "\" (only --benchmark_* flags are passed through)");
    for (const char* r : {"--benchmark_out", "--benchmark_filter", "--benchmark_repetitions"})
      if (a.rfind(r, 0) == 0)
        throw InputError("bench: " + a + " is set by usvbench bench itself (use --out, --filter, --repetitions)");
  }
  if (std::string(USVBENCH_BUILD_TYPE) != "Release")
    std::fprintf(stderr,
                 "usvbench bench: warning: this is a %s build, not Release; its timings are not representative "
                 "(configure with -DCMAKE_BUILD_TYPE=Release)\n",
                 *USVBENCH_BUILD_TYPE ? USVBENCH_BUILD_TYPE : "untyped");

  OutputDir dir(opt.out);
  const std::string json_tmp = dir.staged("bench.json");
  std::vector<std::string> args = {"usvbench bench", "--benchmark_out=" + json_tmp, "--benchmark_out_format=json",
                                   "--benchmark_repetitions=" + std::to_string(opt.repetitions)};
  if (!opt.filter.empty()) args.push_back("--benchmark_filter=" + opt.filter);
  args.insert(args.end(), opt.benchmark_args.begin(), opt.benchmark_args.end());
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  int argc = static_cast<int>(args.size());
  benchmark::Initialize(&argc, argv.data());
  if (argc > 1) throw InputError(std::string("bench: unrecognised benchmark flag ") + argv[1]);

  const auto& infos = register_all();
  const auto context = build_context();
  for (const auto& [k, v] : context) benchmark::AddCustomContext(k, v);
  const std::size_t n = benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (n == 0) throw InputError("bench: --filter \"" + opt.filter + "\" matches no benchmark (see --benchmark_list_tests)");

  const std::string raw = [&] {
    std::ifstream in(json_tmp, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }();
  const std::string clean = sanitize_benchmark_json(raw);
  if (clean != raw) {
    std::ofstream o(json_tmp, std::ios::binary | std::ios::trunc);
    o << clean;
    if (!o) throw std::runtime_error("cannot write " + json_tmp);
  }
  json bj = load_json_file(json_tmp);
  const auto rows = timing_rows(bj, infos);
  dir.write_text("timing.csv", timing_csv(rows));
  std::string md = timing_md(rows, bj.value("context", json::object()));
  if (opt.filter.empty()) {
    // The full run also evaluates the paper's computational claim (benchmarks/bench_claim.hpp):
    // interleaved control-update timings, and instruction counts where valgrind is installed.
    const ControlCosts costs = measure_control_costs();
    DerivativeInstructions ins;
    if (opt.usvbench_exe.empty())
      ins.note = "no usvbench executable to run under callgrind";
    else
      ins = count_c10_instructions(opt.usvbench_exe);
    const ClaimResult c10 = binn_cost_claim(costs, ins);
    dir.write_json("claim_c10.json", claims_json({c10}));
    md += "\n## Claim " + c10.id + ": " + c10.verdict + "\n\n" + c10.claim + ".\n\nMeasurement: " + c10.measurement +
          "\n\nNumbers: " + c10.numbers + "\n";
    std::printf("bench: claim %s %s (%s)\n", c10.id.c_str(), c10.verdict.c_str(), c10.numbers.c_str());
  }
  dir.write_text("timing.md", md);
  dir.commit();

  FigureDraw figs;
  if (opt.figures) {
    figs = draw_figures(ResultKind::bench, opt.out);  // a failure is a warning with the redraw command
    if (!figs.ok()) {  // the note between the markers that `usvbench figures DIR` replaces
      Report note("");
      note.figures_not_drawn(figs.report_note(opt.out));
      write_file_atomic(opt.out + "/timing.md", md + "\n" + note.markdown().substr(3));
    }
    throw_if_interrupted();
  }
  std::printf("bench: %zu benchmarks; bench.json, timing.csv, timing.md%s in %s\n", n,
              opt.figures && figs.ok() ? ", figures/timing.png" : "", opt.out.c_str());
  return static_cast<int>(n);
}

}  // namespace usv::bench
