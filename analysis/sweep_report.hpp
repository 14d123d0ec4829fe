// The Markdown/HTML report of a Monte Carlo sweep (report.md, report.html),
// drawn from its typed summary (analysis/sweep_summary.hpp).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "analysis/report.hpp"
#include "analysis/sweep_summary.hpp"

namespace usv {

// runs and master_seed describe the sweep; figures are file names under figures/.
Report sweep_report(long runs, std::uint64_t master_seed, const SweepSummary& s, const std::vector<std::string>& figures);

// A rank statistic for a table: the number, "never", "diverged", or "—" (no runs).
std::string outcome_cell(const std::optional<stats::Outcome>& o, int digits = 4);

}  // namespace usv
