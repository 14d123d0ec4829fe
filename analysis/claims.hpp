// The paper's claims (sections 4-5) and the measurement that tests each one,
// evaluated from the metrics of the reproduction runs. Nothing here is
// hard-coded: every verdict is computed from the numbers passed in.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "analysis/metric_schema.hpp"
#include "core/params.hpp"

namespace usv {

struct ClaimResult {
  std::string id;
  std::string claim;        // what the paper says, with its section/figure
  std::string measurement;  // how we test it
  std::string verdict;      // "holds" | "partly" | "does not hold" | "not testable"
  std::string numbers;      // the measured values behind the verdict
  // For claims on the control input: the verdicts under other accurate
  // integrations ("robust: ..." or "NOT ROBUST: ..."); empty if not checked.
  std::string robustness;
};

// Run key: "<scenario>/<config>", e.g. "straight/binn_ntsm", "circle/binn_ntsm-ndob".
using RunMetricsMap = std::map<std::string, RunMetrics>;

std::vector<ClaimResult> evaluate_claims(const RunMetricsMap& runs);

json claims_json(const std::vector<ClaimResult>& claims);

}  // namespace usv
