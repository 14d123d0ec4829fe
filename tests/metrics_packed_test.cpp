// analysis/metrics.*: the accumulator's packed form (SSE2 packets, integrands
// kept in registers) equals the plain scalar accumulation, written out here,
// bit for bit on random node sequences (signs and magnitudes 1e-9 to 1e9,
// uneven steps, single-node runs).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "analysis/metrics.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

// The plain accumulation (the accumulator as it was before its integrands were
// packed into SSE2 packets): one array of integrands per node, scalar loops.
struct PlainMetrics {
  enum { kIae, kIse, kItae, kIaeUe, kIaeVe, kEffortU, kEffortR, kSaturated, kRateSaturated, kDistErr,
         kDistErrExt = kDistErr + 3,
         kDistSq = kDistErrExt + 3, kN = kDistSq + 3 };
  double band, steady_start, vband;
  bool have_prev = false;
  double t0 = 0, t_prev = 0, duration = 0, final_ep = 0;
  std::array<double, kN> integral{}, g_prev{};
  double tau_prev_u = 0, tau_prev_r = 0, peak_u = 0, peak_r = 0, chat_u = 0, chat_r = 0;
  double ise_steady = 0, steady_duration = 0;
  bool vel_settled = false, cand = false;
  double vel_time = 0, settle_time = 0, peak_since = 0;

  void on_step(const StepInfo& s) {
    auto sq = [](double v) { return v * v; };
    std::array<double, kN> g;
    g[kIae] = s.ep;
    g[kIse] = s.ep * s.ep;
    g[kItae] = s.t * s.ep;
    g[kIaeUe] = std::fabs(s.ue);
    g[kIaeVe] = std::fabs(s.ve);
    g[kEffortU] = sq(s.tau[0]);
    g[kEffortR] = sq(s.tau[2]);
    g[kSaturated] = s.saturated ? 1.0 : 0.0;
    g[kRateSaturated] = s.rate_saturated ? 1.0 : 0.0;
    for (int i = 0; i < 3; ++i) {
      g[kDistErr + i] = sq(s.tau_d_hat[i] - s.tau_d_lumped[i]);
      g[kDistErrExt + i] = sq(s.tau_d_hat[i] - s.tau_d[i]);
      g[kDistSq + i] = sq(s.tau_d_lumped[i]);
    }
    if (!have_prev) {
      t0 = s.t;
      have_prev = true;
      peak_u = std::fabs(s.tau[0]);
      peak_r = std::fabs(s.tau[2]);
    } else {
      const double h = s.t - t_prev, hh = 0.5 * h;
      for (int k = 0; k < kN; ++k) integral[k] += hh * (g_prev[k] + g[k]);
      chat_u += std::fabs(s.tau[0] - tau_prev_u);
      chat_r += std::fabs(s.tau[2] - tau_prev_r);
      if (s.t > steady_start) {
        double ta = t_prev, e2a = g_prev[kIse];
        if (ta < steady_start) {
          e2a += (g[kIse] - e2a) * (steady_start - ta) / h;
          ta = steady_start;
        }
        ise_steady += 0.5 * (s.t - ta) * (e2a + g[kIse]);
        steady_duration += s.t - ta;
      }
      duration = s.t - t0;
    }
    peak_u = std::max(peak_u, std::fabs(s.tau[0]));
    peak_r = std::max(peak_r, std::fabs(s.tau[2]));
    if (s.ep >= band) {
      cand = false;
    } else if (!cand) {
      cand = true;
      settle_time = s.t;
      peak_since = s.ep;
    } else {
      peak_since = std::max(peak_since, s.ep);
    }
    if (s.ue * s.ue + s.ve * s.ve >= vband * vband) {
      vel_settled = false;
    } else if (!vel_settled) {
      vel_settled = true;
      vel_time = s.t;
    }
    final_ep = s.ep;
    t_prev = s.t;
    tau_prev_u = s.tau[0];
    tau_prev_r = s.tau[2];
    g_prev = g;
  }
  RunMetrics result() const {
    RunMetrics r;
    using M = Metric;
    const double T = duration;
    const auto& I = integral;
    r[M::iae] = I[kIae];
    r[M::ise] = I[kIse];
    r[M::itae] = I[kItae];
    r[M::iae_ue] = I[kIaeUe];
    r[M::iae_ve] = I[kIaeVe];
    r[M::final_ep] = final_ep;
    r[M::effort_tau_u] = I[kEffortU];
    r[M::effort_tau_r] = I[kEffortR];
    r[M::peak_tau_u] = peak_u;
    r[M::peak_tau_r] = peak_r;
    if (T > 0) {
      r[M::rms_ep] = std::sqrt(I[kIse] / T);
      r[M::chattering_tau_u] = chat_u / T;
      r[M::chattering_tau_r] = chat_r / T;
      r[M::saturated_fraction] = I[kSaturated] / T;
      r[M::rate_saturated_fraction] = I[kRateSaturated] / T;
      const M err[3] = {M::dist_rms_error_u, M::dist_rms_error_v, M::dist_rms_error_r};
      const M ext[3] = {M::dist_rms_error_ext_u, M::dist_rms_error_ext_v, M::dist_rms_error_ext_r};
      const M rms[3] = {M::dist_rms_u, M::dist_rms_v, M::dist_rms_r};
      for (int i = 0; i < 3; ++i) {
        r[err[i]] = std::sqrt(I[kDistErr + i] / T);
        r[ext[i]] = std::sqrt(I[kDistErrExt + i] / T);
        r[rms[i]] = std::sqrt(I[kDistSq + i] / T);
      }
    }
    if (steady_duration > 0) r[M::rms_ep_steady] = std::sqrt(ise_steady / steady_duration);
    if (vel_settled) r[M::settling_time_velocity] = vel_time;
    if (cand) {
      r[M::settling_time] = settle_time;
      r[M::peak_ep_after_settling] = peak_since;
    }
    return r;
  }
};

TEST(MetricsAccumulator, PackedAccumulationEqualsThePlainScalarFormBitForBit) {
  std::mt19937_64 g(5);
  std::uniform_real_distribution<double> u(-1, 1), e(-30, 30);
  auto wide = [&] { return u(g) * std::exp2(e(g)); };  // signs and magnitudes from 1e-9 to 1e9
  for (int trial = 0; trial < 40; ++trial) {
    const double band = 0.5, vband = 0.3, steady_start = 0.37 + 0.01 * trial;
    MetricsAccumulator acc(band, steady_start, vband);
    PlainMetrics plain{band, steady_start, vband};
    const int n = trial % 5 == 0 ? 1 : 500;  // also a run of a single node
    double t = 0;
    for (int k = 0; k < n; ++k) {
      StepInfo s;
      s.t = t;
      s.ep = trial % 2 ? std::fabs(u(g)) : std::fabs(wide());  // crosses the band both ways
      s.ue = 0.4 * u(g);
      s.ve = trial % 3 ? 0.4 * u(g) : wide();
      s.tau = Vec3(wide(), wide(), wide());
      s.tau_d = Vec3(wide(), wide(), wide());
      s.tau_d_hat = Vec3(wide(), wide(), wide());
      s.tau_d_lumped = Vec3(wide(), wide(), wide());
      s.saturated = u(g) > 0.3;
      s.rate_saturated = u(g) > 0.6;
      acc.on_step(s);
      plain.on_step(s);
      t += 1e-3 * (1.0 + 0.5 * u(g));  // uneven steps, as DP5 takes them
    }
    const RunMetrics a = acc.result(RunStatus{}), b = plain.result();
    for (const auto& d : metric_schema()) {
      if (d.id == Metric::t_end || d.id == Metric::b_guarded_steps || d.id == Metric::steps ||
          d.id == Metric::rejected_steps || d.id == Metric::wall_seconds)
        continue;  // from RunStatus, not accumulated
      const double x = a[d.id], y = b[d.id];
      EXPECT_TRUE(std::memcmp(&x, &y, sizeof x) == 0 || (std::isnan(x) && std::isnan(y)))
          << d.name << " trial " << trial << ": " << x << " vs " << y;
    }
  }
}

}  // namespace
}  // namespace usv
