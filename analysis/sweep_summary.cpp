// Sweep statistics per configuration and paired comparisons; definitions in sweep_summary.hpp.
#include "analysis/sweep_summary.hpp"
#include "analysis/numbers.hpp"
#include "analysis/sweep_columns.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/random.hpp"

namespace usv {

std::uint64_t bootstrap_seed(std::uint64_t master, const std::string& stream) {
  return rng::derive_seed(master, stream.c_str());
}

stats::ConfidenceInterval finite_ci(const std::vector<double>& v, const stats::BootstrapParams& b, std::uint64_t seed) {
  return stats::bootstrap_mean_ci(v, b.resamples, b.level, seed);
}

const char* row_status_name(RowStatus s) {
  switch (s) {
    case RowStatus::ok: return "ok";
    case RowStatus::diverged: return "diverged";
    case RowStatus::invalid: return "invalid";
  }
  return "?";
}

const std::vector<Metric>& summary_metrics() {
  static const std::vector<Metric> m = [] {
    std::vector<Metric> out;
    for (const auto& d : metric_schema())
      if (d.in_summary) out.push_back(d.id);
    return out;
  }();
  return m;
}

std::optional<stats::Outcome> outcome_of(const RunRecord& r, Metric m) {
  switch (r.status) {
    case RowStatus::invalid: return std::nullopt;
    case RowStatus::diverged: return stats::Outcome::diverged();
    case RowStatus::ok: break;
  }
  const double v = r.metrics[m];
  if (std::isfinite(v)) return stats::Outcome::finite(v);
  if (metric_def(m).missing == Missing::censored) return stats::Outcome::never();
  return std::nullopt;  // not defined for this run
}

const char* failure_counting_text() {
  return "Every run counts. A diverged run ranks worse than any finished run in every metric; a run that never "
         "settles has its settling time censored at +infinity, worse than any finite value but better than a "
         "diverged run (order: finite values < never < diverged, ties within a class). Medians, percentiles, "
         "the Wilcoxon signed-rank test and the win rate use all these runs, so a median or percentile can be "
         "\"never\" or \"diverged\"; the mean, standard deviation and bootstrap CI are over the finite values only, "
         "reported with the counts of never-settled and diverged runs. Runs whose draw gave an invalid scenario, "
         "and metrics not defined for a run, are left out and counted.";
}

SweepSummary summarise_sweep(const std::vector<std::string>& configs, std::uint64_t master_seed,
                             const stats::BootstrapParams& bootstrap, const std::vector<RunRecord>& records) {
  std::vector<const RunRecord*> refs;
  refs.reserve(records.size());
  for (const auto& r : records) refs.push_back(&r);
  return summarise_sweep(configs, master_seed, bootstrap, refs);
}

SweepSummary summarise_sweep(const std::vector<std::string>& configs, std::uint64_t master_seed,
                             const stats::BootstrapParams& bootstrap, const std::vector<const RunRecord*>& records) {
  SweepSummary s;
  s.configs = configs;
  s.bootstrap = bootstrap;
  const std::size_t nc = configs.size();
  std::vector<long> run_ids;
  for (const RunRecord* r : records) {
    if (r->config >= nc) throw std::invalid_argument("summarise_sweep: configuration index out of range");
    run_ids.push_back(r->run);
  }
  std::sort(run_ids.begin(), run_ids.end());
  run_ids.erase(std::unique(run_ids.begin(), run_ids.end()), run_ids.end());
  const std::size_t nr = run_ids.size();
  // table[c][i]: the record of configuration c in the i-th run present (by run index).
  std::vector<std::vector<const RunRecord*>> table(nc, std::vector<const RunRecord*>(nr, nullptr));
  for (const RunRecord* r : records) {
    const std::size_t i = std::lower_bound(run_ids.begin(), run_ids.end(), r->run) - run_ids.begin();
    if (table[r->config][i]) throw std::invalid_argument("summarise_sweep: two records for one (run, configuration)");
    table[r->config][i] = r;
  }
  const auto& metrics = summary_metrics();
  for (std::size_t c = 0; c < nc; ++c) {
    ConfigSummary cs;
    cs.name = configs[c];
    for (const RunRecord* r : table[c]) {
      if (!r) continue;
      ++cs.runs;
      if (r->status == RowStatus::ok) ++cs.ok;
      if (r->status == RowStatus::diverged) ++cs.diverged;
      if (r->status == RowStatus::invalid) ++cs.invalid;
    }
    const long finished = cs.ok + cs.diverged;
    cs.divergence_rate = finished > 0 ? static_cast<double>(cs.diverged) / static_cast<double>(finished) : kNaN;
    cs.divergence_wilson95 = stats::wilson_interval(cs.diverged, finished);
    s.diverged += cs.diverged;
    for (Metric m : metrics) {
      MetricSummary ms;
      ms.metric = m;
      std::vector<stats::Outcome> all;
      std::vector<double> finite;
      for (const RunRecord* r : table[c]) {
        if (!r) continue;
        const auto o = outcome_of(*r, m);
        if (!o) {
          ++ms.left_out;
          continue;
        }
        all.push_back(*o);
        if (o->cls == stats::OutcomeClass::finite) finite.push_back(o->value);
        else if (o->cls == stats::OutcomeClass::never) ++ms.never;
        else ++ms.diverged;
      }
      ms.finite = static_cast<long>(finite.size());
      ms.mean = stats::mean(finite);
      ms.std = stats::sample_std(finite);
      ms.mean_ci = finite_ci(finite, bootstrap,
                             bootstrap_seed(master_seed, "bootstrap/" + configs[c] + "/" + metric_name(m)));
      ms.p5 = stats::outcome_percentile(all, 5);
      ms.median = stats::outcome_percentile(all, 50);
      ms.p95 = stats::outcome_percentile(all, 95);
      cs.metrics.push_back(ms);
    }
    s.per_config.push_back(std::move(cs));
  }
  for (std::size_t c = 1; c < nc; ++c) {
    for (Metric m : metrics) {
      PairedComparison pc;
      pc.config = c;
      pc.metric = m;
      std::vector<stats::Outcome> a, b;  // a: this configuration, b: the reference
      std::vector<double> d;             // finite pairs
      for (std::size_t i = 0; i < nr; ++i) {
        if (!table[c][i] || !table[0][i]) continue;
        const auto x = outcome_of(*table[c][i], m), y = outcome_of(*table[0][i], m);
        if (!x || !y) continue;
        a.push_back(*x);
        b.push_back(*y);
        const int cmp = stats::compare_outcomes(*x, *y);
        (cmp < 0 ? pc.wins : cmp == 0 ? pc.ties : pc.losses) += 1;
        if (x->cls == stats::OutcomeClass::finite && y->cls == stats::OutcomeClass::finite)
          d.push_back(x->value - y->value);
      }
      pc.pairs = static_cast<long>(a.size());
      pc.finite_pairs = static_cast<long>(d.size());
      pc.win_rate = stats::outcome_win_rate(a, b);
      pc.mean_difference = stats::mean(d);
      pc.difference_ci = finite_ci(
          d, bootstrap,
          bootstrap_seed(master_seed, "bootstrap-paired/" + configs[c] + "/" + configs[0] + "/" + metric_name(m)));
      pc.wilcoxon = stats::wilcoxon_signed_rank(stats::outcome_differences(a, b));
      pc.in_family = pc.pairs > 0;
      pc.p_holm = kNaN;
      s.paired.push_back(pc);
    }
  }
  adjust_paired_family(s);
  return s;
}

void adjust_paired_family(SweepSummary& s) {
  std::vector<double> family_p;
  for (const auto& pc : s.paired)
    if (pc.in_family) family_p.push_back(pc.wilcoxon.p_value);
  const std::vector<double> adjusted = stats::holm_adjust(family_p);
  std::size_t k = 0;
  for (auto& pc : s.paired)
    if (pc.in_family) pc.p_holm = adjusted[k++];
  s.family_size = static_cast<long>(family_p.size());
}

}  // namespace usv
