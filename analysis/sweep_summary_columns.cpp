// summarise_sweep() from columns (sweep_columns.hpp). Each statistic is built
// exactly as in sweep_summary.cpp: the same samples in the same (run) order,
// handed to the same functions with the same bootstrap streams, so the two give
// the same bits (tests/sweep_summary_test.cpp compares their files).
#include "analysis/sweep_columns.hpp"
#include "analysis/numbers.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/random.hpp"

namespace usv {

namespace {

// The inverse of encode_outcome; false where left out.
bool decode(double v, stats::Outcome& o) {
  if (std::isnan(v)) return false;
  if (v == kInf) o = stats::Outcome::never();
  else if (v == -kInf) o = stats::Outcome::diverged();
  else o = stats::Outcome::finite(v);
  return true;
}

MetricSummary metric_summary(Metric m, const double* col, const std::int8_t* status, std::size_t nr,
                             const std::string& config, std::uint64_t master_seed, const stats::BootstrapParams& b) {
  MetricSummary ms;
  ms.metric = m;
  std::vector<stats::Outcome> all;
  std::vector<double> finite;
  for (std::size_t i = 0; i < nr; ++i) {
    if (status[i] == kNoRecord) continue;
    stats::Outcome o;
    if (!decode(col[i], o)) {
      ++ms.left_out;
      continue;
    }
    all.push_back(o);
    if (o.cls == stats::OutcomeClass::finite) finite.push_back(o.value);
    else if (o.cls == stats::OutcomeClass::never) ++ms.never;
    else ++ms.diverged;
  }
  ms.finite = static_cast<long>(finite.size());
  ms.mean = stats::mean(finite);
  ms.std = stats::sample_std(finite);
  ms.mean_ci = finite_ci(finite, b, bootstrap_seed(master_seed, "bootstrap/" + config + "/" + metric_name(m)));
  ms.p5 = stats::outcome_percentile(all, 5);
  ms.median = stats::outcome_percentile(all, 50);
  ms.p95 = stats::outcome_percentile(all, 95);
  return ms;
}

PairedComparison paired(std::size_t c, Metric m, const double* col, const double* ref, const std::int8_t* status,
                        const std::int8_t* ref_status, std::size_t nr, const std::vector<std::string>& configs,
                        std::uint64_t master_seed, const stats::BootstrapParams& b) {
  PairedComparison pc;
  pc.config = c;
  pc.metric = m;
  std::vector<stats::Outcome> xa, xb;  // a: this configuration, b: the reference
  std::vector<double> d;               // finite pairs
  for (std::size_t i = 0; i < nr; ++i) {
    if (status[i] == kNoRecord || ref_status[i] == kNoRecord) continue;
    stats::Outcome x, y;
    if (!decode(col[i], x) || !decode(ref[i], y)) continue;
    xa.push_back(x);
    xb.push_back(y);
    const int cmp = stats::compare_outcomes(x, y);
    (cmp < 0 ? pc.wins : cmp == 0 ? pc.ties : pc.losses) += 1;
    if (x.cls == stats::OutcomeClass::finite && y.cls == stats::OutcomeClass::finite) d.push_back(x.value - y.value);
  }
  pc.pairs = static_cast<long>(xa.size());
  pc.finite_pairs = static_cast<long>(d.size());
  pc.win_rate = stats::outcome_win_rate(xa, xb);
  pc.mean_difference = stats::mean(d);
  pc.difference_ci =
      finite_ci(d, b, bootstrap_seed(master_seed, "bootstrap-paired/" + configs[c] + "/" + configs[0] + "/" + metric_name(m)));
  pc.wilcoxon = stats::wilcoxon_signed_rank(stats::outcome_differences(xa, xb));
  pc.in_family = pc.pairs > 0;
  pc.p_holm = kNaN;
  return pc;
}

}  // namespace

double encode_outcome(const RunRecord& r, Metric m) {
  const auto o = outcome_of(r, m);
  if (!o) return kNaN;
  switch (o->cls) {
    case stats::OutcomeClass::finite: return o->value;
    case stats::OutcomeClass::never: return kInf;
    case stats::OutcomeClass::diverged: return -kInf;
  }
  return kNaN;
}

std::size_t metrics_per_pass(std::size_t configs, std::size_t runs, std::size_t budget_bytes) {
  const std::size_t column = std::max<std::size_t>(1, configs * runs * sizeof(double));
  return std::max<std::size_t>(1, budget_bytes / column);
}

SweepSummary summarise_sweep_columns(const std::vector<std::string>& configs, std::uint64_t master_seed,
                                     const stats::BootstrapParams& bootstrap, const SweepColumns& cols,
                                     std::size_t per_pass) {
  const std::size_t nc = configs.size(), nr = cols.runs;
  if (cols.status.size() != nc * nr) throw std::invalid_argument("summarise_sweep_columns: status size mismatch");
  SweepSummary s;
  s.configs = configs;
  s.bootstrap = bootstrap;
  const auto& metrics = summary_metrics();
  for (std::size_t c = 0; c < nc; ++c) {
    ConfigSummary cs;
    cs.name = configs[c];
    for (std::size_t i = 0; i < nr; ++i) {
      const std::int8_t st = cols.status[c * nr + i];
      if (st == kNoRecord) continue;
      ++cs.runs;
      if (st == static_cast<std::int8_t>(RowStatus::ok)) ++cs.ok;
      if (st == static_cast<std::int8_t>(RowStatus::diverged)) ++cs.diverged;
      if (st == static_cast<std::int8_t>(RowStatus::invalid)) ++cs.invalid;
    }
    const long finished = cs.ok + cs.diverged;
    cs.divergence_rate = finished > 0 ? static_cast<double>(cs.diverged) / static_cast<double>(finished) : kNaN;
    cs.divergence_wilson95 = stats::wilson_interval(cs.diverged, finished);
    s.diverged += cs.diverged;
    cs.metrics.resize(metrics.size());
    s.per_config.push_back(std::move(cs));
  }
  if (nc > 1) s.paired.resize((nc - 1) * metrics.size());
  per_pass = std::max<std::size_t>(1, per_pass);
  std::vector<std::vector<double>> loaded;
  for (std::size_t first = 0; first < metrics.size(); first += per_pass) {
    const std::size_t last = std::min(metrics.size(), first + per_pass);
    const std::vector<Metric> batch(metrics.begin() + static_cast<std::ptrdiff_t>(first),
                                    metrics.begin() + static_cast<std::ptrdiff_t>(last));
    loaded.assign(batch.size(), {});
    cols.load(batch, loaded);
    for (const auto& col : loaded)
      if (col.size() != nc * nr) throw std::invalid_argument("summarise_sweep_columns: column size mismatch");
    // Jobs: per metric of the batch, nc configuration summaries then nc - 1 paired
    // comparisons. Each writes its own slot and draws its bootstrap from its own
    // named stream, so the result does not depend on the thread count (OpenMP).
    const long per_metric = static_cast<long>(2 * nc - 1);
    const long jobs = static_cast<long>(batch.size()) * per_metric;
    std::vector<std::string> errors(static_cast<std::size_t>(jobs));
#pragma omp parallel for schedule(dynamic, 1)
    for (long j = 0; j < jobs; ++j) {
      const std::size_t k = static_cast<std::size_t>(j / per_metric), c = static_cast<std::size_t>(j % per_metric);
      const std::vector<double>& col = loaded[k];
      try {
        if (c < nc)
          s.per_config[c].metrics[first + k] = metric_summary(
              batch[k], col.data() + c * nr, cols.status.data() + c * nr, nr, configs[c], master_seed, bootstrap);
        else {
          const std::size_t pc = c - nc + 1;  // configurations 1 .. nc - 1 against the reference
          s.paired[(pc - 1) * metrics.size() + first + k] =
              paired(pc, batch[k], col.data() + pc * nr, col.data(), cols.status.data() + pc * nr, cols.status.data(),
                     nr, configs, master_seed, bootstrap);
        }
      } catch (const std::exception& e) {
        errors[static_cast<std::size_t>(j)] = e.what();
      }
    }
    for (const auto& e : errors)
      if (!e.empty()) throw std::runtime_error("summarise_sweep_columns: " + e);
  }
  adjust_paired_family(s);
  return s;
}

}  // namespace usv
