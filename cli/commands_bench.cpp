// usvbench bench: the Google Benchmark family in-process (benchmarks/bench_runner.hpp);
// without USVBENCH_HAVE_BENCHMARKS the subcommand exists and reports it was not built.
#include <cstdio>
#include <filesystem>
#include <system_error>
#include <string>

#include "cli/commands.hpp"
#include "experiments/io/output_lock.hpp"
#ifdef USVBENCH_HAVE_BENCHMARKS
#include "benchmarks/bench_runner.hpp"
#endif

namespace usv::cli {
namespace {

class BenchCommand : public Command {
 public:
  std::string out, filter;
  int reps = 1;
  bool no_figures = false;

  int run() override {
#ifdef USVBENCH_HAVE_BENCHMARKS
    usv::bench::BenchOptions bo;
    bo.out = out;
    bo.filter = filter;
    bo.repetitions = reps;
    bo.benchmark_args = sub->remaining();
    bo.figures = !no_figures;
    // This executable, which C10 runs under callgrind (`usvbench simulate`).
    std::error_code ec;
    const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec) bo.usvbench_exe = self.string();
    const usv::OutputLock lock(out, usv::ResultKind::bench);
    usv::bench::run_bench(bo);
    return kExitOk;
#else
    std::fprintf(stderr, "usvbench: bench was not built (configure with -DUSVBENCH_BUILD_BENCHMARKS=ON and "
                         "libbenchmark-dev installed)\n");
    return kExitFailure;
#endif
  }
};

}  // namespace

CommandPtr setup_bench(CLI::App& app) {
  auto c = std::make_unique<BenchCommand>();
  auto* bench = c->sub = app.add_subcommand(
      "bench",
      "Time every controller x observer (control update, closed-loop derivative, RK4 step over ~1000 states "
      "recorded from a paper_straight run), whole paper runs (RK4, DP5), cost scaling and Monte Carlo "
      "throughput with Google Benchmark; writes bench.json, timing.csv, timing.md, figures/timing.png");
  bench->add_option("--out,-o", c->out, "Output folder")->required();
  bench->add_option("--filter", c->filter,
                    "Only benchmarks whose name matches this regex, e.g. '^control/' or 'binn_ntsm.binn/neso' "
                    "(names: control|derivative|rk4_step/<controller[.derivatives]>/<observer>, "
                    "run/<scenario>/<rk4|dp5>, scaling/..., montecarlo/threads:<n>)");
  bench->add_option("--repetitions", c->reps, "Repetitions of every benchmark (median, min, max over them)")
      ->check(integer_in(1, 1000000))->capture_default_str();
  bench->add_flag("--no-figures", c->no_figures, "Skip figures/timing.png");
  bench->allow_extras();
  bench->footer(
      "Further Google Benchmark flags are passed through, e.g. --benchmark_min_time=0.05 or "
      "--benchmark_list_tests=true. Timings on a shared machine are noisy: compare instruction counts "
      "(scripts/instructions.sh, valgrind callgrind) across versions. Warns when the build is not Release.");
  return c;
}

}  // namespace usv::cli
