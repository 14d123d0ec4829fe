// The statistics of `usvbench benchmark` beyond analysis/statistics.hpp
// (docs/benchmark_statistics.md): bootstrap intervals of a median and of a
// paired win rate, the bootstrap distribution of the controllers' ranks, and
// the minimum detectable effect of a paired signed-rank test. Pure functions;
// randomness only through an explicit seed (core/random.hpp), so every number
// is reproducible bit for bit.
#pragma once

#include <cstdint>
#include <vector>

#include "analysis/statistics.hpp"

namespace usv::stats {

// Phi^-1(p) for p in (0, 1): the standard normal quantile, by Newton's method
// on 0.5 erfc(-z / sqrt 2) = p from a bisection start (|error| < 1e-14).
double normal_quantile(double p);

// Percentile bootstrap interval of the median (as bootstrap_mean_ci, the
// statistic being median()): B resamples of the n values with replacement,
// indices from rng::Rng(seed, "bootstrap-median", stream). estimate = median(x).
ConfidenceInterval bootstrap_median_ci(const std::vector<double>& x, int resamples, double level, std::uint64_t seed,
                                       std::uint64_t stream = 0);

// Percentile bootstrap interval of win_rate(a, b) (the fraction of pairs with
// a_i < b_i, ties 1/2), resampling the pairs (i.e. the draws) with
// replacement; indices from rng::Rng(seed, "bootstrap-winrate", stream).
ConfidenceInterval bootstrap_win_rate_ci(const std::vector<double>& a, const std::vector<double>& b, int resamples,
                                         double level, std::uint64_t seed, std::uint64_t stream = 0);

// Ranks of k controllers whose scores on the same n draws are scores[c][i]
// (lower is better; all rows of equal length n >= 1). Each of B bootstrap
// resamples draws n draw indices with replacement (the same indices for every
// controller, so the pairing by common random numbers is kept; indices from
// rng::Rng(seed, "bootstrap-rank", stream)), computes each controller's median
// over them and ranks the medians 1..k (ties share the average rank).
//   p_first[c]   = mean over resamples of [c ranks first], a tie for first among
//                  m controllers giving each 1/m (so sum_c p_first = 1);
//   mean_rank[c] = mean over resamples of c's rank;
//   rank_lower/upper[c] = percentiles 100 (1 - level)/2 and 100 (1 + level)/2 of c's rank.
struct RankBootstrap {
  std::vector<double> p_first, mean_rank, rank_lower, rank_upper;
};
RankBootstrap bootstrap_ranks(const std::vector<std::vector<double>>& scores, int resamples, double level,
                              std::uint64_t seed, std::uint64_t stream = 0);

// The minimum detectable effect of a two-sided paired signed-rank test on n
// pairs at significance alpha with the given power, for differences of
// standard deviation sd: the shift delta with
//   delta = (z_{1 - alpha/2} + z_{power}) sd / sqrt(n 3 / pi),
// the normal-theory power formula of the paired z test with n scaled by the
// signed-rank test's asymptotic relative efficiency 3/pi under normal
// differences (Lehmann, Nonparametrics, 1975, sec. 4.2). NaN if n < 1 or sd is not finite.
double minimum_detectable_effect(int n, double sd, double alpha, double power = 0.8);

}  // namespace usv::stats
