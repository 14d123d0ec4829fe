// SinusoidsDisturbance's shared-angle evaluation and its fallback equal the
// term-by-term channel sums bit for bit; its grid evaluator (the
// angle-addition recurrence on RK4's stage times, not bit-exact) stays within
// a derived bound of eval(t) and of long double sinl/cosl over full runs.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "disturbances/sinusoids.hpp"
#include "float_bits.hpp"

namespace usv {
namespace {

using test::same_bits;
using test::sweep_inputs;
using test::ulp_distance;

TEST(SinusoidsDisturbance, SharedAngleSinusoidsEqualTheTermByTermChannelSumsBitForBit) {
  // eq. 50 (paper_circle) plus a repeated angle within one channel, a phase and a bias.
  std::array<SinusoidChannel, 3> ch;
  ch[0].scale = 1e5;
  ch[0].terms = {{1.0, 0.2, 0.0, false}, {1.0, 0.5, 0.0, true}, {0.5, 0.5, 0.0, false}};
  ch[1].scale = 1e4;
  ch[1].bias = 3.0;
  ch[1].terms = {{1.0, 0.1, 0.0, false}, {1.0, 0.4, 0.7, true}};
  ch[2].scale = 1e6;
  ch[2].terms = {{1.0, 0.5, 0.0, false}, {1.0, 0.3, 0.0, true}, {2.0, 0.4, 0.7, false}};
  const SinusoidsDisturbance d(ch);
  for (int i = 0; i <= 4000; ++i) {
    const double t = i * 0.0505;
    const Vec3 v = d.eval(t);
    for (int c = 0; c < 3; ++c) EXPECT_TRUE(same_bits(v[c], ch[c].eval(t))) << "t=" << t << " channel " << c;
  }
}

// The recurrence against direct evaluation over a full run of RK4's stage-time
// sequence t_n = n dt, t_n + dt/2 (each distinct time once, in order, as
// TimeInputCache asks), step h = dt/2. Bound, per unit amplitude of a term
// (u = 2^-53 = 1.1e-16):
//  - the anchor: glibc's sin, cos within 1 ulp: <= 2u;
//  - each recurrence step: (sin, cos)(omega h) within 1 ulp each, so the
//    matrix is a rotation up to 2u per entry, and the 4 products and 2 sums
//    round by <= 2u of |(s, c)| ~ 1 per component: <= 6u of norm per step;
//    over at most kReanchor = 1024 steps (first order, linear growth) <= 6.2e3 u;
//  - the time: the recurrence sits at t_a + k h exactly, the caller's t at its
//    rounded n dt + dt/2, within kTimeTol (|t| + h) = 16u (|t| + h) by the
//    acceptance test: an angle error <= omega 16u (|t| + h) <= 0.5 * 16u * 200.1 = 1.6e3 u
//    for omega <= 0.5, t <= 200;
//  - eval's own angle omega t + phase rounds by <= u |omega t| <= 100 u.
// Sum ~ 8e3 u = 9e-13 < 1e-12: |tau_c - eval_c| <= 1e-12 scale_c sum_k |a_k| (+ the
// few-ulp rounding of the sums with scale amplitude folded, covered by the same margin), and the same
// bound plus eval's 1-ulp terms against long double sinl/cosl.
TEST(SinusoidsDisturbance, GridRecurrenceStaysWithinItsBoundOfDirectEvaluationOverFullRuns) {
  std::array<SinusoidChannel, 3> ch;  // eq. 49 (paper_straight) and eq. 50's 0.4 t + 0.7 with a bias
  ch[0].scale = 1e3;
  ch[0].terms = {{1.0, 0.2, 0.0, false}, {1.0, 0.5, 0.0, true}};
  ch[1].scale = 1e2;
  ch[1].bias = 3.0;
  ch[1].terms = {{1.0, 0.1, 0.0, false}, {2.0, 0.4, 0.7, true}};
  ch[2].scale = 1e4;
  ch[2].terms = {{1.0, 0.5, 0.0, false}, {1.0, 0.3, 0.0, true}};
  const SinusoidsDisturbance d(ch);
  double weight[3];
  for (int c = 0; c < 3; ++c) {
    weight[c] = 0.0;
    for (const auto& k : ch[c].terms) weight[c] += std::fabs(k.amplitude);
    weight[c] *= ch[c].scale;
  }
  auto exact = [&](int c, double t) {  // long double, term by term
    long double sum = 0.0L;
    for (const auto& k : ch[c].terms) {
      const long double th = static_cast<long double>(k.omega) * t + k.phase;
      sum += k.amplitude * (k.cosine ? cosl(th) : sinl(th));
    }
    return static_cast<double>(ch[c].bias + ch[c].scale * sum);
  };
  for (const double dt : {1e-3, 1e-2}) {
    const double t_final = 200.0;
    const long n_end = std::lround(t_final / dt);
    auto ev = d.grid_evaluator(0.5 * dt);
    ASSERT_NE(ev, nullptr);
    auto* g = dynamic_cast<SinusoidsGridEvaluator*>(ev.get());
    ASSERT_NE(g, nullptr);
    double worst[3] = {0, 0, 0}, worst_exact[3] = {0, 0, 0};
    long calls = 0;
    for (long n = 0; n <= n_end; ++n) {
      const double tn = static_cast<double>(n) * dt;  // the Rk4Stepper's node times
      for (const double t : {tn, tn + 0.5 * dt}) {
        if (t > t_final) break;
        const Vec3 a = ev->eval(t), b = d.eval(t);
        ++calls;
        for (int c = 0; c < 3; ++c) {
          worst[c] = std::max(worst[c], std::fabs(a[c] - b[c]) / weight[c]);
          if (n % 97 == 0) worst_exact[c] = std::max(worst_exact[c], std::fabs(a[c] - exact(c, t)) / weight[c]);
        }
      }
    }
    for (int c = 0; c < 3; ++c) {
      EXPECT_LE(worst[c], 1e-12) << "dt=" << dt << " channel " << c;
      EXPECT_LE(worst_exact[c], 1e-12 + 4e-16) << "dt=" << dt << " channel " << c;
    }
    // Not vacuous: all but the anchors (one per kReanchor steps) went through the recurrence.
    EXPECT_EQ(g->anchors() + g->advances(), calls);
    EXPECT_LE(g->anchors(), calls / SinusoidsGridEvaluator::kReanchor + 1);
  }
  // Off the grid (other steps, backwards, repeats): an anchor each time, glibc's
  // sin and cos as in eval(t); only the sums differ (scale amplitude_k folded,
  // another order): a few u of scale sum |amplitude| (+ u |bias|).
  auto ev = d.grid_evaluator(5e-4);
  auto* g = dynamic_cast<SinusoidsGridEvaluator*>(ev.get());
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(0.0, 200.0);
  for (int i = 0; i < 2000; ++i) {
    const double t = U(rng);
    const Vec3 a = ev->eval(t), b = d.eval(t);
    for (int c = 0; c < 3; ++c)
      EXPECT_LE(std::fabs(a[c] - b[c]), 1e-15 * weight[c] + 4e-16 * std::fabs(ch[c].bias)) << "t=" << t << " channel " << c;
  }
  EXPECT_EQ(g->anchors(), 2000);
}

TEST(SinusoidsDisturbance, TermByTermFallbackBeyondTheFlatArraysEqualsTheChannelSums) {
  std::array<SinusoidChannel, 3> ch;
  for (int k = 0; k < 20; ++k) ch[k % 3].terms.push_back({1.0 + k, 0.05 * (k + 1), 0.1 * k, k % 2 == 0});
  ch[1].bias = -2.0;
  ch[2].scale = 1e3;
  const SinusoidsDisturbance d(ch);  // 20 distinct angles: more than the flat arrays hold
  for (int i = 0; i <= 1000; ++i) {
    const double t = i * 0.137;
    const Vec3 v = d.eval(t);
    for (int c = 0; c < 3; ++c) EXPECT_TRUE(same_bits(v[c], ch[c].eval(t))) << "t=" << t << " channel " << c;
  }
}

}  // namespace
}  // namespace usv
