// Claim C10, the paper's computational claim (conclusion (2), section 5): "The
// BINN simplifies the controller design process, resulting in faster
// derivation and smaller computational requirements". Tested on what is
// measurable at run time: the cost of one control update
// (ClosedLoop::control: controller + NESO) of binn_ntsm with BINN derivatives
// against ntsm (the same law with exact analytic derivatives) and binn_ntsm
// with first-order-filter derivatives, over ~1000 closed-loop states recorded
// from a paper_straight run of each, timed with std::chrono in interleaved
// repetitions, and, where valgrind is installed, instructions per closed-loop
// derivative counted by callgrind (benchmarks/bench_instructions.hpp).
//
// Verdict (documented margin m, default 10 %): with r = binn / exact, of the
// instruction counts when they were measured (stable on a shared machine), else
// of the median times: r < 1 - m "holds", r > 1 + m "does not hold", otherwise
// "inconclusive". `usvbench bench` writes the result to claim_c10.json; the
// reproduction (claims.json) does not time anything.
#pragma once

#include <string>

#include "analysis/claims.hpp"

namespace usv {

struct ControlCost {
  std::string label;                  // "binn_ntsm.binn/neso"
  double median_ns = 0, min_ns = 0, max_ns = 0;  // per control update, over the repetitions
  int states = 0;                     // recorded states cycled over
  int repetitions = 0;
};

struct ControlCostOptions {
  int states = 1000;        // recorded states per configuration
  double t_final = 100.0;   // horizon of the recording run (paper_straight: 100 s)
  int repetitions = 41;     // timed repetitions per configuration (interleaved)
  int passes = 5;           // passes over all states per repetition
  double margin = 0.10;     // noise margin of the verdict
};

struct ControlCosts {
  ControlCost binn, exact, filtered;
};

// Instructions per closed-loop derivative of the same three configurations
// (callgrind); measured false when valgrind is absent or the count failed
// (`note` says why).
struct DerivativeInstructions {
  bool measured = false;
  double binn = 0, exact = 0, filtered = 0;
  std::string note;
};

ControlCosts measure_control_costs(const ControlCostOptions& opt = {});

// "holds" | "does not hold" | "inconclusive" from the two medians.
std::string binn_cost_verdict(double binn_ns, double exact_ns, double margin = 0.10);

ClaimResult binn_cost_claim(const ControlCosts& costs, const DerivativeInstructions& instructions,
                            double margin = 0.10);

}  // namespace usv
