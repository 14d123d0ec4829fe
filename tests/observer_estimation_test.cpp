// Disturbance estimation of the ndob and leso observers on known disturbances,
// in the closed loop of paper_straight (binn_ntsm, paper gains, exact model).
//
// ndob: the estimate error e = tau_d - tau_d^ obeys e' = -K e + tau_d' exactly
// (observers/ndob.hpp), so for tau_d = A f(w t) (f = sin, cos) its steady state
// is e = A |G| f(w t + arg G), G(jw) = jw / (jw + K), and the transient decays
// as exp(-K t). Checked pointwise against the run: agreement to 4e-12 of the
// amplitude (K = 1.7). Measured (eq. 49, K = 1.7, t in [20, 100] s): RMS error
// 215 N (surge), 4.35 N (sway), 2.25e3 N m (yaw), i.e. 22.0 %, 6.5 %, 23.3 % of
// the disturbance RMS.
//
// leso: no exact closed form (the channels couple through F1^ - F1, which
// depends on nu - nu^), so the test bounds the measured RMS error, checks that
// it shrinks as the bandwidth omega0 grows and compares it with the decoupled
// per-axis transfer. Measured (eq. 49, t in [20, 100] s), relative to the
// disturbance RMS per channel (u, v, r): omega0 = 3 (default): 0.394, 0.450,
// 0.413; omega0 = 10: 0.119, 0.072, 0.125. Both observers recover a constant
// disturbance once the heading is constant (ndob ~1e-12, leso ~6e-7 relative
// at t = 100 s).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>

#include "experiments/sim/simulation.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

struct Term {
  double amplitude;  // scale * amplitude
  double omega;
  bool cosine;
};

// tau_d per channel as sums of sin/cos terms with zero phase (eq. 49).
const std::vector<Term> kEq49[3] = {
    {{1e3, 0.2, false}, {1e3, 0.5, true}},
    {{1e2, 0.1, false}},
    {{1e4, 0.5, false}, {1e4, 0.3, true}},
};

json eq49_disturbance() {
  json d = {{"type", "sinusoids"}};
  const char* names[3] = {"tau_du", "tau_dv", "tau_dr"};
  for (int i = 0; i < 3; ++i) {
    json terms = json::array();
    for (const Term& t : kEq49[i])
      terms.push_back({{"function", t.cosine ? "cos" : "sin"}, {"omega", t.omega}, {"amplitude", t.amplitude}});
    d[names[i]] = {{"scale", 1.0}, {"terms", terms}};
  }
  return d;
}

class Collect final : public SampleSink {
 public:
  void on_sample(const Sample& s) override { samples.push_back(s); }
  std::vector<Sample> samples;
};

std::vector<Sample> run(const json& observer, const json& disturbance, double t_final = 100.0,
                        const json& controller = nullptr) {
  json j = test::paper_scenario("paper_straight");
  if (!controller.is_null()) j["controller"] = controller;
  j["observer"] = observer;
  j["disturbance"] = disturbance;
  j["simulation"]["t_final"] = t_final;
  const Scenario sc = build_scenario(j);
  Collect c;
  const RunStatus st = run_simulation(sc, c);
  EXPECT_FALSE(st.diverged) << st.diverged_reason;
  return c.samples;
}

// RMS over t >= t0 of tau_d^ - tau_d and of tau_d, per channel.
void rms(const std::vector<Sample>& s, double t0, Vec3& err, Vec3& dist) {
  err.setZero();
  dist.setZero();
  int n = 0;
  for (const Sample& x : s) {
    if (x.t < t0) continue;
    err += (x.tau_d_hat - x.tau_d).cwiseAbs2();
    dist += x.tau_d.cwiseAbs2();
    ++n;
  }
  err = (err / n).cwiseSqrt();
  dist = (dist / n).cwiseSqrt();
}

// Pointwise check of e = tau_d - tau_d^ against the steady state of e' = -K e + tau_d'.
void check_ndob_lag(const json& observer, const Vec3& K) {
  const auto s = run(observer, eq49_disturbance());
  double worst = 0;
  for (const Sample& x : s) {
    if (x.t < 20.0) continue;  // transient exp(-K t) < 1e-6 of tau_d(0) for K >= 0.8
    for (int i = 0; i < 3; ++i) {
      double pred = 0, scale = 0;
      for (const Term& t : kEq49[i]) {
        const std::complex<double> jw(0.0, t.omega);
        const std::complex<double> G = jw / (jw + K[i]);
        const double ph = t.omega * x.t + std::arg(G);
        pred += t.amplitude * std::abs(G) * (t.cosine ? std::cos(ph) : std::sin(ph));
        scale += t.amplitude;
      }
      const double e = x.tau_d[i] - x.tau_d_hat[i];
      EXPECT_NEAR(e, pred, 1e-6 * scale) << "t=" << x.t << " channel " << i;
      worst = std::max(worst, std::fabs(e - pred) / scale);
    }
  }
  Vec3 err, dist;
  rms(s, 20.0, err, dist);
  std::printf("ndob K = (%g, %g, %g): max |e - e_predicted| / amplitude = %.3g; RMS error (u, v, r) = %.4g N, "
              "%.4g N, %.4g N m; relative %.3f, %.3f, %.3f\n",
              K[0], K[1], K[2], worst, err[0], err[1], err[2], err[0] / dist[0], err[1] / dist[1],
              err[2] / dist[2]);
}

TEST(ObserverEstimation, NdobErrorIsTheFirstOrderLagOfTheDisturbanceRate) {
  check_ndob_lag({{"type", "ndob"}}, Vec3(1.7, 1.7, 1.7));  // defaults
  check_ndob_lag({{"type", "ndob"}, {"K", {1.7, 0.8, 3.0}}}, Vec3(1.7, 0.8, 3.0));
}

TEST(ObserverEstimation, ConstantDisturbanceIsRecovered) {
  const json bias = {{"type", "sinusoids"},
                     {"tau_du", {{"bias", 2e3}, {"terms", json::array()}}},
                     {"tau_dv", {{"bias", -1e2}, {"terms", json::array()}}},
                     {"tau_dr", {{"bias", 2e4}, {"terms", json::array()}}}};
  const Vec3 truth{2e3, -1e2, 2e4};
  for (const char* type : {"ndob", "leso"}) {
    // smc settles by t = 41 s, so the heading is constant long before t = 100 s:
    // the earth-frame d = J M^-1 tau_d that leso estimates is then constant too.
    const auto s = run({{"type", type}}, bias, 100.0, {{"type", "smc"}});
    const Sample& last = s.back();
    const Vec3 rel = (last.tau_d_hat - truth).cwiseQuotient(truth).cwiseAbs();
    std::printf("%s, constant tau_d: relative error at t = 100 s: %.3g, %.3g, %.3g\n", type, rel[0], rel[1], rel[2]);
    const double tol = std::string(type) == "ndob" ? 1e-9 : 1e-5;
    for (int i = 0; i < 3; ++i) EXPECT_LT(rel[i], tol) << type << " channel " << i;
  }
}

// Per-axis LESO error transfer z3 error / d = s (s^2 + 3 w0 s + 3 w0^2) / (s + w0)^3,
// ignoring the F1^ coupling: RMS ratio for the eq. 49 terms.
double leso_decoupled_ratio(int channel, double w0) {
  double num = 0, den = 0;
  for (const Term& t : kEq49[channel]) {
    const std::complex<double> s(0.0, t.omega);
    const std::complex<double> G = s * (s * s + 3.0 * w0 * s + 3.0 * w0 * w0) / std::pow(s + w0, 3);
    num += t.amplitude * t.amplitude * std::norm(G);
    den += t.amplitude * t.amplitude;
  }
  return std::sqrt(num / den);
}

TEST(ObserverEstimation, LesoErrorShrinksWithBandwidth) {
  Vec3 rel[2];
  const double w0s[2] = {3.0, 10.0};
  for (int k = 0; k < 2; ++k) {
    const double w = w0s[k];
    const auto s = run({{"type", "leso"}, {"omega0", {w, w, w}}}, eq49_disturbance());
    Vec3 err, dist;
    rms(s, 20.0, err, dist);
    rel[k] = err.cwiseQuotient(dist);
    std::printf("leso omega0 = %g: RMS error (u, v, r) = %.4g N, %.4g N, %.4g N m; relative %.4f, %.4f, %.4f "
                "(decoupled per-axis estimate %.4f, %.4f, %.4f)\n",
                w, err[0], err[1], err[2], rel[k][0], rel[k][1], rel[k][2], leso_decoupled_ratio(0, w),
                leso_decoupled_ratio(1, w), leso_decoupled_ratio(2, w));
  }
  // Measured: omega0 = 3: 0.394, 0.450, 0.413; omega0 = 10: 0.119, 0.072, 0.125.
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(rel[0][i], 0.5) << "omega0 = 3, channel " << i;
    EXPECT_LT(rel[1][i], 0.15) << "omega0 = 10, channel " << i;
    EXPECT_LT(rel[1][i], 0.5 * rel[0][i]) << "channel " << i;
  }
  // Surge and yaw follow the decoupled estimate within 10 %; sway (tau_dv is
  // 1/100 of tau_dr) is dominated by leakage from the other channels.
  for (int k = 0; k < 2; ++k)
    for (int i : {0, 2}) EXPECT_NEAR(rel[k][i], leso_decoupled_ratio(i, w0s[k]), 0.1 * rel[k][i]);
}

}  // namespace
}  // namespace usv
