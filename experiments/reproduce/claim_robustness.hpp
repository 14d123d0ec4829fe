// Claims that rest on the control input (C4, C5, C6) re-evaluated with two
// other accurate integrations of the same runs, RK4 at dt/2 and Dormand-Prince
// 5(4) at rtol = atol = 1e-6 (an error-controlled step, independent of the
// fixed dt; 1e-8 costs ten times the CPU and moves no verdict). The yaw law's tau_r with the printed gains is
// ill-conditioned (sig^(1/3) of ve' of order 1e-9): positions agree to below a
// millimetre between such integrations while tau_r differs by tens of per cent,
// so a verdict on tau that flips with the integrator is reported as not robust.
#pragma once

#include <string>
#include <vector>

#include "analysis/claims.hpp"
#include "experiments/reproduce/reproduce.hpp"

namespace usv {

struct IntegratorVariant {
  std::string name;                  // as shown in the report, e.g. "RK4 dt/2"
  std::vector<std::string> overrides;  // dotted key=value, applied to the run's scenario
};

// The claims checked, and the two variants (dt/2 is taken from each run's own dt).
const std::vector<std::string>& robustness_claim_ids();
std::vector<IntegratorVariant> robustness_variants(double dt);

// A run re-computed with one variant ("skipped" says why a run is not re-run:
// sign switching has a discontinuous right-hand side, on which an adaptive
// method's step size collapses).
struct VariantRun {
  std::size_t plan_index = 0;
  std::size_t variant = 0;
  json spec;
  std::string skipped;
};

// The re-runs needed by the claims checked: every run of the primary and
// limited scenarios with the controllers the claims compare.
std::vector<VariantRun> robustness_plan(const std::vector<ReproductionRun>& plan);

// Re-evaluates the claims with each variant's metrics in place of the base
// runs' and fills ClaimResult::robustness of the claims checked.
void assess_robustness(std::vector<ClaimResult>& claims, const std::vector<ReproductionRun>& plan,
                       const RunMetricsMap& base, const std::vector<VariantRun>& variants,
                       const std::vector<RunMetrics>& variant_metrics);

}  // namespace usv
