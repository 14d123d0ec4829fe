// Summary statistics and paired tests; definitions in statistics.hpp.
#include "analysis/statistics.hpp"
#include "analysis/numbers.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/params.hpp"
#include "core/random.hpp"

namespace usv::stats {

namespace {

// Percentile of an already sorted, non-empty sample.
double percentile_sorted(const std::vector<double>& s, double p) {
  if (!(p >= 0.0 && p <= 100.0)) throw std::invalid_argument("percentile: p must be in [0, 100]");
  const std::size_t n = s.size();
  const double h = static_cast<double>(n - 1) * (p / 100.0);
  const double jf = std::floor(h);
  const auto j = static_cast<std::size_t>(jf);
  if (j + 1 >= n) return s[n - 1];
  const double g = h - jf;
  return s[j] + g * (s[j + 1] - s[j]);
}
}  // namespace

std::vector<double> finite_only(const std::vector<double>& x) {
  std::vector<double> out;
  out.reserve(x.size());
  for (double v : x)
    if (std::isfinite(v)) out.push_back(v);
  return out;
}

double mean(const std::vector<double>& x) {
  if (x.empty()) return kNaN;
  double s = 0;
  for (double v : x) s += v;
  return s / static_cast<double>(x.size());
}

double sample_std(const std::vector<double>& x) {
  if (x.size() < 2) return kNaN;
  const double m = mean(x);
  double ss = 0;
  for (double v : x) ss += (v - m) * (v - m);
  return std::sqrt(ss / static_cast<double>(x.size() - 1));
}

double percentile(std::vector<double> x, double p) {
  if (!(p >= 0.0 && p <= 100.0)) throw std::invalid_argument("percentile: p must be in [0, 100]");
  if (x.empty()) return kNaN;
  std::sort(x.begin(), x.end());
  return percentile_sorted(x, p);
}

std::vector<double> percentiles(std::vector<double> x, const std::vector<double>& ps) {
  for (double p : ps)
    if (!(p >= 0.0 && p <= 100.0)) throw std::invalid_argument("percentiles: p must be in [0, 100]");
  std::vector<double> out(ps.size(), kNaN);
  if (x.empty()) return out;
  std::sort(x.begin(), x.end());
  for (std::size_t i = 0; i < ps.size(); ++i) out[i] = percentile_sorted(x, ps[i]);
  return out;
}

double median(std::vector<double> x) { return percentile(std::move(x), 50.0); }

ConfidenceInterval bootstrap_mean_ci(const std::vector<double>& x, int resamples, double level,
                                     std::uint64_t seed) {
  if (resamples < 1) throw std::invalid_argument("bootstrap_mean_ci: resamples must be >= 1");
  if (!(level > 0.0 && level < 1.0)) throw std::invalid_argument("bootstrap_mean_ci: level must be in (0, 1)");
  ConfidenceInterval ci;
  ci.level = level;
  ci.resamples = resamples;
  ci.estimate = mean(x);
  if (x.empty()) {
    ci.lower = ci.upper = kNaN;
    return ci;
  }
  const std::size_t n = x.size();
  rng::Rng gen(seed, "bootstrap");
  std::vector<double> means(static_cast<std::size_t>(resamples));
  for (auto& m : means) {
    double s = 0;
    for (std::size_t i = 0; i < n; ++i) s += x[gen.below(n)];
    m = s / static_cast<double>(n);
  }
  std::sort(means.begin(), means.end());
  ci.lower = percentile_sorted(means, 100.0 * (1.0 - level) / 2.0);
  ci.upper = percentile_sorted(means, 100.0 * (1.0 + level) / 2.0);
  return ci;
}

void BootstrapParams::validate(const std::string& path) const {
  if (resamples < 1) fail_key(path, "resamples", "must be >= 1 (got " + std::to_string(resamples) + ")");
  if (!(level > 0.0 && level < 1.0)) fail_key(path, "level", "must be in (0, 1) (got " + format_number(level) + ")");
}

std::vector<double> paired_differences(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size())
    throw std::invalid_argument("paired_differences: samples differ in length (" + std::to_string(a.size()) +
                                " vs " + std::to_string(b.size()) + ")");
  std::vector<double> d(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) d[i] = a[i] - b[i];
  return d;
}

double wilcoxon_exact_cdf(int n, double w) {
  if (n < 0) throw std::invalid_argument("wilcoxon_exact_cdf: n must be >= 0");
  if (n > 1000) throw std::invalid_argument("wilcoxon_exact_cdf: n too large for the exact distribution");
  const int max_sum = n * (n + 1) / 2;
  if (w < 0) return 0.0;
  if (w >= max_sum) return 1.0;
  // count[s] = number of subsets of {1..k} with sum s, as probabilities
  // (each step halves: count/2^k stays in [0, 1], no overflow for any n).
  std::vector<double> f(static_cast<std::size_t>(max_sum) + 1, 0.0);
  f[0] = 1.0;
  int top = 0;
  for (int k = 1; k <= n; ++k) {
    top += k;
    for (int s = top; s >= 0; --s) {
      const double with_k = s >= k ? f[static_cast<std::size_t>(s - k)] : 0.0;
      f[static_cast<std::size_t>(s)] = 0.5 * (f[static_cast<std::size_t>(s)] + with_k);
    }
  }
  const int wi = static_cast<int>(std::floor(w));
  double cdf = 0;
  for (int s = 0; s <= wi; ++s) cdf += f[static_cast<std::size_t>(s)];
  return std::min(1.0, cdf);
}

WilcoxonResult wilcoxon_signed_rank(const std::vector<double>& differences, int exact_max_n) {
  WilcoxonResult r;
  std::vector<double> d;
  d.reserve(differences.size());
  for (double v : differences) {
    if (std::isnan(v)) throw std::invalid_argument("wilcoxon_signed_rank: NaN difference");
    if (v == 0.0)
      ++r.n_zero;
    else
      d.push_back(v);
  }
  const std::size_t n = d.size();
  r.n = static_cast<int>(n);
  if (n == 0) {
    r.p_value = 1.0;
    r.exact = true;
    return r;
  }
  // Average ranks of |d|.
  std::vector<std::size_t> idx(n);
  for (std::size_t i = 0; i < n; ++i) idx[i] = i;
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return std::fabs(d[a]) < std::fabs(d[b]); });
  std::vector<double> rank(n);
  double tie_term = 0;  // sum (t^3 - t)
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i + 1;
    while (j < n && std::fabs(d[idx[j]]) == std::fabs(d[idx[i]])) ++j;
    const double avg = 0.5 * (static_cast<double>(i + 1) + static_cast<double>(j));  // ranks i+1..j
    for (std::size_t k = i; k < j; ++k) rank[idx[k]] = avg;
    const double t = static_cast<double>(j - i);
    if (j - i > 1) {
      r.ties = true;
      tie_term += t * t * t - t;
    }
    i = j;
  }
  for (std::size_t i = 0; i < n; ++i) (d[i] > 0 ? r.w_plus : r.w_minus) += rank[i];
  r.statistic = std::min(r.w_plus, r.w_minus);
  const double nn = static_cast<double>(n);
  if (!r.ties && r.n <= exact_max_n) {
    r.exact = true;
    r.p_value = std::min(1.0, 2.0 * wilcoxon_exact_cdf(r.n, r.statistic));
    return r;
  }
  const double e = nn * (nn + 1) / 4.0;
  const double var = nn * (nn + 1) * (2 * nn + 1) / 24.0 - tie_term / 48.0;
  if (!(var > 0)) {
    r.p_value = 1.0;
    return r;
  }
  r.z = std::max(0.0, std::fabs(r.w_plus - e) - 0.5) / std::sqrt(var);
  r.p_value = std::min(1.0, std::erfc(r.z / std::sqrt(2.0)));
  return r;
}

double win_rate(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size())
    throw std::invalid_argument("win_rate: samples differ in length (" + std::to_string(a.size()) + " vs " +
                                std::to_string(b.size()) + ")");
  if (a.empty()) return kNaN;
  double wins = 0;
  for (std::size_t i = 0; i < a.size(); ++i) wins += a[i] < b[i] ? 1.0 : (a[i] == b[i] ? 0.5 : 0.0);
  return wins / static_cast<double>(a.size());
}

int compare_outcomes(const Outcome& a, const Outcome& b) {
  if (a.cls != b.cls) return a.cls < b.cls ? -1 : 1;
  if (a.cls != OutcomeClass::finite) return 0;
  return a.value < b.value ? -1 : (b.value < a.value ? 1 : 0);
}

const char* outcome_class_name(OutcomeClass c) {
  static const char* const names[] = {"finite", "never", "diverged"};
  return names[static_cast<int>(c)];
}

std::optional<Outcome> outcome_percentile(std::vector<Outcome> x, double p) {
  if (!(p >= 0.0 && p <= 100.0)) throw std::invalid_argument("outcome_percentile: p must be in [0, 100]");
  if (x.empty()) return std::nullopt;
  std::sort(x.begin(), x.end(), [](const Outcome& a, const Outcome& b) { return compare_outcomes(a, b) < 0; });
  const std::size_t n = x.size();
  const double h = static_cast<double>(n - 1) * (p / 100.0);
  const double jf = std::floor(h);
  const auto j = static_cast<std::size_t>(jf);
  const double g = h - jf;
  if (j + 1 >= n || g == 0.0) return x[j];
  const Outcome& lo = x[j];
  const Outcome& hi = x[j + 1];
  if (hi.cls != OutcomeClass::finite) return hi;  // sorted: hi is the worse one
  return Outcome::finite(lo.value + g * (hi.value - lo.value));
}

std::vector<double> outcome_differences(const std::vector<Outcome>& a, const std::vector<Outcome>& b) {
  if (a.size() != b.size()) throw std::invalid_argument("outcome_differences: samples differ in length");
  constexpr double inf = std::numeric_limits<double>::infinity();
  std::vector<double> d(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].cls == OutcomeClass::finite && b[i].cls == OutcomeClass::finite) d[i] = a[i].value - b[i].value;
    else if (a[i].cls == b[i].cls) d[i] = 0.0;
    else d[i] = a[i].cls > b[i].cls ? inf : -inf;
  }
  return d;
}

double outcome_win_rate(const std::vector<Outcome>& a, const std::vector<Outcome>& b) {
  if (a.size() != b.size()) throw std::invalid_argument("outcome_win_rate: samples differ in length");
  if (a.empty()) return kNaN;
  double wins = 0;
  for (std::size_t i = 0; i < a.size(); ++i) wins += 0.5 * (1 - compare_outcomes(a[i], b[i]));
  return wins / static_cast<double>(a.size());
}

Interval wilson_interval(long k, long n, double z) {
  if (n < 0 || k < 0 || k > n) throw std::invalid_argument("wilson_interval: need 0 <= k <= n");
  if (!(z > 0)) throw std::invalid_argument("wilson_interval: z must be > 0");
  if (n == 0) return {0.0, 1.0};
  const double nn = static_cast<double>(n), p = static_cast<double>(k) / nn, z2 = z * z;
  const double denom = 1.0 + z2 / nn;
  const double centre = (p + z2 / (2 * nn)) / denom;
  const double half = z / denom * std::sqrt(p * (1 - p) / nn + z2 / (4 * nn * nn));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

std::vector<double> holm_adjust(const std::vector<double>& p) {
  const std::size_t m = p.size();
  for (double v : p)
    if (std::isnan(v)) throw std::invalid_argument("holm_adjust: NaN p-value");
  std::vector<std::size_t> idx(m);
  for (std::size_t i = 0; i < m; ++i) idx[i] = i;
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return p[a] < p[b]; });
  std::vector<double> out(m);
  double running = 0;
  for (std::size_t r = 0; r < m; ++r) {
    running = std::max(running, std::min(1.0, static_cast<double>(m - r) * p[idx[r]]));
    out[idx[r]] = running;
  }
  return out;
}

EmpiricalCdf::EmpiricalCdf(std::vector<double> x) : sorted_(std::move(x)) {
  for (double v : sorted_)
    if (std::isnan(v)) throw std::invalid_argument("EmpiricalCdf: NaN in the sample");
  std::sort(sorted_.begin(), sorted_.end());
}

double EmpiricalCdf::operator()(double t) const {
  if (sorted_.empty()) return 0.0;
  const auto it = std::upper_bound(sorted_.begin(), sorted_.end(), t);
  return static_cast<double>(it - sorted_.begin()) / static_cast<double>(sorted_.size());
}

std::vector<EmpiricalCdf::Step> EmpiricalCdf::steps() const {
  std::vector<Step> out;
  const double n = static_cast<double>(sorted_.size());
  for (std::size_t i = 0; i < sorted_.size(); ++i)
    if (i + 1 == sorted_.size() || sorted_[i + 1] != sorted_[i]) out.push_back({sorted_[i], static_cast<double>(i + 1) / n});
  return out;
}

}  // namespace usv::stats
