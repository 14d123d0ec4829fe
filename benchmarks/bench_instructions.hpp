// Instructions per closed-loop derivative, counted by valgrind's callgrind: the
// stable cost figure on a shared machine, where times are noisy. Used by
// `usvbench bench` for claim C10 (benchmarks/bench_claim.hpp); the same method
// as scripts/instructions.sh.
//
// Method: `usvbench simulate` of the configuration on paper_straight (RK4, dt
// 1e-3, a trajectory row every t1 only, so that file output adds almost
// nothing) at two horizons t1 < t2 under callgrind; the difference of the total
// instruction counts (Ir) divided by the derivatives of the extra horizon, 4 per
// RK4 step x (t2 - t1) / dt. Start-up, parsing and file writing cancel in the
// difference.
#pragma once

#include <string>

#include "benchmarks/bench_claim.hpp"
#include "benchmarks/bench_states.hpp"

namespace usv {

struct InstructionOptions {
  double t1 = 2.0, t2 = 4.0;  // the two horizons, s
  double dt = 1e-3;           // RK4 step, s
};

// The first executable `valgrind` in the folders of PATH; empty if there is none.
std::string find_valgrind();

// The total Ir of a callgrind output file (its "summary:" or "totals:" line);
// throws std::runtime_error naming the file if it has neither.
long long callgrind_total(const std::string& callgrind_out);

// (ir_t2 - ir_t1) / (4 round((t2 - t1) / dt)).
double instructions_per_derivative(long long ir_t1, long long ir_t2, const InstructionOptions& opt);

// Counts one configuration: runs `usvbench_exe simulate` twice under `valgrind`
// in a private temporary folder (removed on every path, also on SIGINT/SIGTERM,
// which stop the child too). Throws std::runtime_error if a run fails.
double count_derivative_instructions(const std::string& valgrind, const std::string& usvbench_exe,
                                     const BenchConfig& config, const InstructionOptions& opt = {});

// binn_ntsm.binn, ntsm.exact and binn_ntsm.filtered, all with NESO, as
// measure_control_costs times them; measured false with the reason in `note`
// when valgrind is absent or a count failed (an interrupt still propagates).
DerivativeInstructions count_c10_instructions(const std::string& usvbench_exe, const InstructionOptions& opt = {});

}  // namespace usv
