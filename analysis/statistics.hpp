// Summary statistics and paired comparisons for Monte Carlo results. Pure
// functions: no I/O, no global state; randomness (bootstrap) only through an
// explicit seed and core/random.hpp, so every number is reproducible.
//
// Conventions:
//   * Inputs are plain samples; NaN/Inf are the caller's business (filter with
//     finite_only() first; a diverged run's metric is not a number to average).
//   * An empty sample gives NaN from the location/scale functions (mean,
//     sample_std, median, percentile) rather than throwing, so a report of an
//     all-diverged cell still renders; invalid arguments (p outside [0, 100],
//     size mismatch, resamples < 1, level outside (0, 1)) throw std::invalid_argument.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace usv::stats {

// The finite entries of x, in order.
std::vector<double> finite_only(const std::vector<double>& x);

// Arithmetic mean. NaN if empty.
double mean(const std::vector<double>& x);

// Sample standard deviation with Bessel's correction, sqrt(sum (x - mean)^2 / (n - 1))
// (numpy std(x, ddof=1)). NaN if n < 2. Two-pass (mean first) for accuracy.
double sample_std(const std::vector<double>& x);

// Percentile p in [0, 100] by linear interpolation between order statistics
// (numpy's default method='linear', Hyndman & Fan 1996 definition 7):
//   sorted x_(0) <= ... <= x_(n-1), h = (n - 1) p / 100, j = floor(h),
//   Q(p) = x_(j) + (h - j) (x_(j+1) - x_(j))      (Q = x_(n-1) when j = n - 1).
// NaN if empty.
double percentile(std::vector<double> x, double p);
// Several percentiles with one sort.
std::vector<double> percentiles(std::vector<double> x, const std::vector<double>& ps);
// percentile(x, 50): the middle value (n odd) or the mean of the two middle values (n even).
double median(std::vector<double> x);

// Percentile-method bootstrap confidence interval of the mean (Efron &
// Tibshirani, An Introduction to the Bootstrap, 1993, ch. 13): B resamples of
// size n drawn with replacement (indices from rng::Rng(seed, "bootstrap")),
// their means m_1..m_B, and
//   lower = percentile(m, 100 (1 - level)/2), upper = percentile(m, 100 (1 + level)/2)
// (percentile as above). Deterministic in (x, resamples, level, seed).
// Empty x: all NaN. n = 1: lower = upper = mean.
struct ConfidenceInterval {
  double estimate = 0;  // the sample mean
  double lower = 0;
  double upper = 0;
  double level = 0.95;
  int resamples = 0;
};
ConfidenceInterval bootstrap_mean_ci(const std::vector<double>& x, int resamples = 2000, double level = 0.95,
                                     std::uint64_t seed = 0);

// Keys for a scenario / Monte Carlo config: {"resamples": 2000, "level": 0.95}.
struct BootstrapParams {
  int resamples = 2000;  // B
  double level = 0.95;   // confidence level of the interval
  template <class Self, class V>
  static void visit(Self& self, V& v) {
    v("resamples", self.resamples);
    v("level", self.level);
  }
  // Throws usv::InputError naming the key (declared in core/params.hpp).
  void validate(const std::string& path) const;
};

// d_i = a_i - b_i (same length, else std::invalid_argument).
std::vector<double> paired_differences(const std::vector<double>& a, const std::vector<double>& b);

// Wilcoxon signed-rank test of H0 "the differences are symmetric about 0",
// two-sided.
//   * Zero differences are dropped (Wilcoxon's original "wilcox" zero method,
//     scipy zero_method="wilcox"); n = number of non-zero differences.
//   * |d_i| ranked 1..n, ties get the average rank; W+ = sum of ranks of
//     positive d_i, W- = n(n+1)/2 - W+, statistic T = min(W+, W-).
//   * Exact (n <= exact_max_n and no tied |d|): the null distribution of W+ is
//     that of the sum of a random subset of {1..n} (all 2^n sign patterns
//     equally likely), counted by dynamic programming;
//       p = min(1, 2 P(W+ <= T)).
//   * Otherwise the normal approximation with tie and continuity correction:
//       E = n(n+1)/4, Var = n(n+1)(2n+1)/24 - sum_ties (t^3 - t)/48,
//       z = max(0, |W+ - E| - 1/2) / sqrt(Var),  p = erfc(z / sqrt 2).
//     (This matches scipy.stats.wilcoxon(..., correction=True, method="approx")
//     except that scipy lets the 1/2 correction overshoot when |W+ - E| < 1/2.)
//   * n = 0 (all pairs equal): p = 1.
// References: Wilcoxon (1945); Hollander, Wolfe & Chicken, Nonparametric
// Statistical Methods, 3rd ed., sec. 3.1; Lehmann, Nonparametrics (1975) for the tie variance.
struct WilcoxonResult {
  int n = 0;          // non-zero differences used
  int n_zero = 0;     // zero differences dropped
  double w_plus = 0;  // sum of ranks of positive differences
  double w_minus = 0;
  double statistic = 0;  // min(w_plus, w_minus)
  double z = 0;          // normal-approximation z (0 for the exact test)
  double p_value = 1;    // two-sided
  bool exact = false;
  bool ties = false;     // tied |d| among the non-zero differences
};
WilcoxonResult wilcoxon_signed_rank(const std::vector<double>& differences, int exact_max_n = 25);
inline WilcoxonResult wilcoxon_signed_rank(const std::vector<double>& a, const std::vector<double>& b,
                                           int exact_max_n = 25) {
  return wilcoxon_signed_rank(paired_differences(a, b), exact_max_n);
}
// Exact null CDF P(W+ <= w) for n untied ranks (exposed for tests).
double wilcoxon_exact_cdf(int n, double w);

// Fraction of pairs with a_i < b_i, ties (a_i == b_i) counting 1/2: for
// "lower is better" metrics, the fraction of runs in which a beats b. NaN if empty.
double win_rate(const std::vector<double>& a, const std::vector<double>& b);

// ---- Every run counts: outcomes ordered finite < never < diverged ----------
//
// A sweep run's metric is an Outcome: a finite value, "never" (the event did
// not happen, e.g. never settled: the value is censored at +infinity), or
// "diverged" (the run failed: worse than any finished run). Rank statistics
// use the total order
//     finite values (by value) < never < diverged,
// with ties within the class "never" and within the class "diverged".
enum class OutcomeClass { finite = 0, never = 1, diverged = 2 };
struct Outcome {
  OutcomeClass cls = OutcomeClass::finite;
  double value = 0;  // meaningful for finite only (+inf otherwise)
  static Outcome finite(double v) { return {OutcomeClass::finite, v}; }
  static Outcome never() { return {OutcomeClass::never, std::numeric_limits<double>::infinity()}; }
  static Outcome diverged() { return {OutcomeClass::diverged, std::numeric_limits<double>::infinity()}; }
};
// -1, 0, +1 as a is better than, tied with, worse than b (lower is better).
int compare_outcomes(const Outcome& a, const Outcome& b);
const char* outcome_class_name(OutcomeClass c);  // "finite", "never", "diverged"

// Percentile p (type 7 as above) of outcomes sorted by the order above. Where
// the interpolation involves a non-finite neighbour, the result is that
// neighbour's class: x_(j) when h = j exactly, otherwise the worse of
// x_(j), x_(j+1) if either is non-finite (a finite value interpolated towards
// +infinity is +infinity). std::nullopt for an empty sample.
std::optional<Outcome> outcome_percentile(std::vector<Outcome> x, double p);

// Paired differences under the order: both finite: a_i - b_i; different
// classes: +inf if a is worse, -inf if a is better (a magnitude above every
// finite difference; all such pairs tie in |d|); the same non-finite class: 0
// (a tie, dropped by the Wilcoxon test). Feed to wilcoxon_signed_rank.
std::vector<double> outcome_differences(const std::vector<Outcome>& a, const std::vector<Outcome>& b);
// Fraction of pairs in which a is better than b under the order, ties 1/2. NaN if empty.
double outcome_win_rate(const std::vector<Outcome>& a, const std::vector<Outcome>& b);

// ---- Binomial proportions and multiple comparisons --------------------------

// z of the two-sided 95 % normal interval, Phi^-1(0.975).
inline constexpr double kZ95 = 1.959963984540054;

// Wilson score interval (Wilson 1927; Brown, Cai & DasGupta 2001) of a
// proportion k/n: with p = k/n,
//   centre = (p + z^2/(2n)) / (1 + z^2/n),
//   half   = z / (1 + z^2/n) * sqrt(p (1 - p)/n + z^2/(4 n^2)),
// [centre - half, centre + half] clipped to [0, 1]. n = 0: [0, 1].
// Throws std::invalid_argument unless 0 <= k <= n and z > 0.
struct Interval {
  double lower = 0, upper = 1;
};
Interval wilson_interval(long k, long n, double z = kZ95);

// Holm's step-down Bonferroni adjustment (Holm 1979) of a family of m
// p-values: sort ascending p_(1) <= ... <= p_(m), adjusted
//   p~_(i) = max_{j <= i} min(1, (m - j + 1) p_(j)),
// returned in the input order. Rejecting p~ <= alpha controls the family-wise
// error rate at alpha. Ties keep their input order. NaN entries throw
// std::invalid_argument (leave untested members out of the family).
std::vector<double> holm_adjust(const std::vector<double>& p);

// Empirical CDF F(t) = #{x_i <= t} / n (right-continuous step function).
class EmpiricalCdf {
 public:
  explicit EmpiricalCdf(std::vector<double> x);
  double operator()(double t) const;  // 0 for an empty sample
  std::size_t size() const { return sorted_.size(); }
  const std::vector<double>& sorted() const { return sorted_; }
  // The steps for plotting: distinct values v_k ascending and F(v_k).
  struct Step {
    double x, F;
  };
  std::vector<Step> steps() const;

 private:
  std::vector<double> sorted_;
};

}  // namespace usv::stats
