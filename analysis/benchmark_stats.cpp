#include "analysis/benchmark_stats.hpp"
#include "analysis/numbers.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/random.hpp"

namespace usv::stats {

namespace {

constexpr double kPi = 3.14159265358979323846;

void check_args(int resamples, double level, const char* who) {
  if (resamples < 1) throw std::invalid_argument(std::string(who) + ": resamples must be >= 1");
  if (!(level > 0.0 && level < 1.0)) throw std::invalid_argument(std::string(who) + ": level must be in (0, 1)");
}

// The median of x (modified in place: partial sorts).
double median_inplace(std::vector<double>& x) {
  const std::size_t n = x.size(), h = (n - 1) / 2;
  std::nth_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(h), x.end());
  const double lo = x[h];
  if (n % 2 == 1) return lo;
  const double hi = *std::min_element(x.begin() + static_cast<std::ptrdiff_t>(h) + 1, x.end());
  return lo == hi ? lo : lo + 0.5 * (hi - lo);
}

ConfidenceInterval interval_of(std::vector<double> samples, double estimate, int resamples, double level) {
  ConfidenceInterval ci;
  ci.estimate = estimate;
  ci.level = level;
  ci.resamples = resamples;
  std::sort(samples.begin(), samples.end());
  ci.lower = percentile(samples, 100.0 * (1.0 - level) / 2.0);
  ci.upper = percentile(samples, 100.0 * (1.0 + level) / 2.0);
  return ci;
}

}  // namespace

double normal_quantile(double p) {
  if (!(p > 0.0 && p < 1.0)) throw std::invalid_argument("normal_quantile: p must be in (0, 1)");
  const auto cdf = [](double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); };
  double lo = -40.0, hi = 40.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (cdf(mid) < p ? lo : hi) = mid;
  }
  double z = 0.5 * (lo + hi);
  for (int i = 0; i < 3; ++i) {  // Newton polish: dPhi/dz = phi(z)
    const double phi = std::exp(-0.5 * z * z) / std::sqrt(2.0 * kPi);
    if (!(phi > 0.0)) break;
    z -= (cdf(z) - p) / phi;
  }
  return z;
}

ConfidenceInterval bootstrap_median_ci(const std::vector<double>& x, int resamples, double level, std::uint64_t seed,
                                       std::uint64_t stream) {
  check_args(resamples, level, "bootstrap_median_ci");
  if (x.empty()) return {kNaN, kNaN, kNaN, level, resamples};
  const std::size_t n = x.size();
  rng::Rng gen(seed, "bootstrap-median", stream);
  std::vector<double> meds(static_cast<std::size_t>(resamples)), r(n);
  for (auto& m : meds) {
    for (std::size_t i = 0; i < n; ++i) r[i] = x[gen.below(n)];
    m = median_inplace(r);
  }
  return interval_of(std::move(meds), median(x), resamples, level);
}

ConfidenceInterval bootstrap_win_rate_ci(const std::vector<double>& a, const std::vector<double>& b, int resamples,
                                         double level, std::uint64_t seed, std::uint64_t stream) {
  check_args(resamples, level, "bootstrap_win_rate_ci");
  if (a.size() != b.size()) throw std::invalid_argument("bootstrap_win_rate_ci: samples differ in length");
  if (a.empty()) return {kNaN, kNaN, kNaN, level, resamples};
  const std::size_t n = a.size();
  std::vector<double> w(n);  // 1 a wins, 1/2 tie, 0 b wins
  for (std::size_t i = 0; i < n; ++i) w[i] = a[i] < b[i] ? 1.0 : (a[i] == b[i] ? 0.5 : 0.0);
  rng::Rng gen(seed, "bootstrap-winrate", stream);
  std::vector<double> rates(static_cast<std::size_t>(resamples));
  for (auto& r : rates) {
    double s = 0;
    for (std::size_t i = 0; i < n; ++i) s += w[gen.below(n)];
    r = s / static_cast<double>(n);
  }
  return interval_of(std::move(rates), win_rate(a, b), resamples, level);
}

RankBootstrap bootstrap_ranks(const std::vector<std::vector<double>>& scores, int resamples, double level,
                              std::uint64_t seed, std::uint64_t stream) {
  check_args(resamples, level, "bootstrap_ranks");
  const std::size_t k = scores.size();
  if (k == 0) return {};
  const std::size_t n = scores[0].size();
  if (n == 0) throw std::invalid_argument("bootstrap_ranks: no draws");
  for (const auto& s : scores)
    if (s.size() != n) throw std::invalid_argument("bootstrap_ranks: controllers differ in their number of draws");
  RankBootstrap out;
  out.p_first.assign(k, 0.0);
  out.mean_rank.assign(k, 0.0);
  std::vector<std::vector<double>> ranks(k, std::vector<double>(static_cast<std::size_t>(resamples)));
  rng::Rng gen(seed, "bootstrap-rank", stream);
  std::vector<std::size_t> idx(n);
  std::vector<double> r(n), med(k);
  for (int b = 0; b < resamples; ++b) {
    for (auto& i : idx) i = gen.below(n);
    for (std::size_t c = 0; c < k; ++c) {
      for (std::size_t i = 0; i < n; ++i) r[i] = scores[c][idx[i]];
      med[c] = median_inplace(r);
    }
    const double best = *std::min_element(med.begin(), med.end());
    const double n_best = static_cast<double>(std::count(med.begin(), med.end(), best));
    for (std::size_t c = 0; c < k; ++c) {
      double below = 0, equal = 0;
      for (std::size_t d = 0; d < k; ++d) {
        below += med[d] < med[c] ? 1.0 : 0.0;
        equal += med[d] == med[c] ? 1.0 : 0.0;
      }
      const double rank = below + (equal + 1.0) / 2.0;  // average of ranks below+1 .. below+equal
      ranks[c][static_cast<std::size_t>(b)] = rank;
      out.mean_rank[c] += rank;
      if (med[c] == best) out.p_first[c] += 1.0 / n_best;
    }
  }
  for (std::size_t c = 0; c < k; ++c) {
    out.p_first[c] /= resamples;
    out.mean_rank[c] /= resamples;
    const auto q = percentiles(ranks[c], {100.0 * (1.0 - level) / 2.0, 100.0 * (1.0 + level) / 2.0});
    out.rank_lower.push_back(q[0]);
    out.rank_upper.push_back(q[1]);
  }
  return out;
}

double minimum_detectable_effect(int n, double sd, double alpha, double power) {
  if (n < 1 || !std::isfinite(sd)) return kNaN;
  if (!(alpha > 0.0 && alpha < 1.0) || !(power > 0.0 && power < 1.0))
    throw std::invalid_argument("minimum_detectable_effect: alpha and power must be in (0, 1)");
  return (normal_quantile(1.0 - alpha / 2.0) + normal_quantile(power)) * sd / std::sqrt(n * 3.0 / kPi);
}

}  // namespace usv::stats
