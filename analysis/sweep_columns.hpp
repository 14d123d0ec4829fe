// The statistics of sweep_summary.hpp from columns instead of records: the
// form a sweep too large to hold in memory is summarised in. The caller (the
// Monte Carlo finalisation, experiments/montecarlo/journal.hpp) keeps one status byte per
// (run, configuration) and loads the metrics a few at a time (one pass over the
// journal per batch), each as one double per (run, configuration). The result
// equals summarise_sweep() over the same records bit for bit: the same samples
// are built in the same (run) order and handed to the same functions.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "analysis/sweep_summary.hpp"

namespace usv {

// One metric of one record as one double: the finite value; +inf for never;
// -inf for diverged; NaN where left out (invalid run, undefined metric).
double encode_outcome(const RunRecord& r, Metric m);

// The seed of one bootstrap stream of the summary, and the bootstrap CI of the
// mean of finite samples: shared by summarise_sweep() and its column form.
std::uint64_t bootstrap_seed(std::uint64_t master, const std::string& stream);
stats::ConfidenceInterval finite_ci(const std::vector<double>& v, const stats::BootstrapParams& b, std::uint64_t seed);

// Status of a (configuration, run) cell: -1 when there is no record, else the RowStatus.
inline constexpr std::int8_t kNoRecord = -1;

struct SweepColumns {
  std::size_t runs = 0;             // run slots, ordered by run index
  std::vector<std::int8_t> status;  // [c * runs + i]: kNoRecord or static_cast<int8_t>(RowStatus)
  // Fills cols[k] (resized by the callee to configs * runs) with encode_outcome
  // of metrics[k] at [c * runs + i]; cells without a record are not read.
  std::function<void(const std::vector<Metric>& metrics, std::vector<std::vector<double>>& cols)> load;
};

// How many metric columns one load() may hold, from a byte budget (at least one).
std::size_t metrics_per_pass(std::size_t configs, std::size_t runs, std::size_t budget_bytes);

// summarise_sweep() from columns; load() is called ceil(|summary_metrics()| / per_pass) times.
SweepSummary summarise_sweep_columns(const std::vector<std::string>& configs, std::uint64_t master_seed,
                                     const stats::BootstrapParams& bootstrap, const SweepColumns& cols,
                                     std::size_t per_pass);

}  // namespace usv
