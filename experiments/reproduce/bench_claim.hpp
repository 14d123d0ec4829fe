// Claim C10, the paper's computational claim (conclusion (2), section 5): "The
// BINN simplifies the controller design process, resulting in faster
// derivation and smaller computational requirements". Tested on what is
// measurable at run time: the cost of one control update
// (ClosedLoop::control: controller + NESO) of binn_ntsm with BINN derivatives
// against ntsm (the same law with exact analytic derivatives) and binn_ntsm
// with first-order-filter derivatives, over ~1000 closed-loop states recorded
// from a paper_straight run of each, timed with std::chrono.
//
// Verdict (documented noise margin m, default 10 %): with r = binn / exact,
//   r < 1 - m  "holds", r > 1 + m  "does not hold", otherwise "inconclusive".
// The reproduction adds the result to claims.json.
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

ControlCosts measure_control_costs(const ControlCostOptions& opt = {});

// "holds" | "does not hold" | "inconclusive" from the two medians.
std::string binn_cost_verdict(double binn_ns, double exact_ns, double margin = 0.10);

ClaimResult binn_cost_claim(const ControlCosts& costs, double margin = 0.10);

// measure_control_costs + binn_cost_claim.
ClaimResult evaluate_binn_cost_claim(const ControlCostOptions& opt = {});

}  // namespace usv
