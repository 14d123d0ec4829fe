// `usvbench reproduce`: the paper's comparison (sections 4.1 and 4.2) run from
// our own code, with figures redrawn from the runs and a report whose claims
// table is computed from the runs' metrics.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/params.hpp"

namespace usv {

struct ReproduceOptions {
  std::string out = "results";
  std::optional<double> t_final;  // shortens every run (tests); default: the paper's horizons
  int threads = 0;                // 0: OpenMP default
  bool figures = true;
  bool progress = false;
  bool robustness = true;         // re-check the claims on tau with two other integrations
};

// One run of the reproduction: a scenario variant and a controller/observer configuration.
struct ReproductionRun {
  std::string scenario;  // straight, circle, straight_limited, circle_limited, circle_heading
  std::string config;    // binn_ntsm, smc, nftsm, ntsm, binn_ntsm-ndob, ..., binn_ntsm-paper_literal
  json spec;             // the scenario JSON
};

// Actuator limits for the "limited" variants (documented in docs/reproduction.md):
// 3e5 N surge (about 1.4x the calm-water resistance d11 u at the straight path's
// 10 m/s) and 2e6 N m yaw (about 1e5 N of lateral force at a 19 m lever arm).
constexpr double kTauUMax = 3e5;
constexpr double kTauRMax = 2e6;

std::vector<ReproductionRun> reproduction_plan(const ReproduceOptions& opt);

// Returns the number of runs that diverged; throws on I/O or plotting failure.
int reproduce(const ReproduceOptions& opt);

}  // namespace usv
