// The gauss_markov disturbance family: sample mean, variance and correlation
// against the parameters, C1 continuity and rate(t) = d/dt eval(t), seed, horizon
// and start, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "core/random.hpp"
#include "disturbances/gauss_markov.hpp"
#include "disturbances/random_sinusoids.hpp"
#include "disturbances/wave_spectrum.hpp"
#include "random_models_util.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

using test::error_of;
using test::expect_rate_matches_fd;
using test::kPi;
using test::make;

// -------------------------------------------------------------- gauss_markov

TEST(RandomModelsGaussMarkov, SampleMeanVarianceAndCorrelationMatchTheParameters) {
  // Long horizon on a coarse grid: 4e5 exact samples per channel.
  const Vec3 T(5.0, 20.0, 2.0), sigma(1e5, 1e4, 1e6), mu(1e3, -50.0, 0.0);
  const double h = 0.5, H = 2e5;
  GaussMarkovParams p;
  p.T = T;
  p.sigma = sigma;
  p.mu = mu;
  p.h = h;
  p.horizon = H;
  const GaussMarkovDisturbance d(p, 314159);
  const long n = d.grid_size();
  ASSERT_EQ(n, static_cast<long>(H / h) + 2);
  for (int c = 0; c < 3; ++c) {
    double s = 0;
    for (long k = 0; k < n; ++k) s += d.grid_value(c, k);
    const double m = s / n;
    double ss = 0;
    for (long k = 0; k < n; ++k) ss += (d.grid_value(c, k) - m) * (d.grid_value(c, k) - m);
    const double var = ss / (n - 1);
    // Lag-T correlation: expected e^{-1}.
    const long lag = std::lround(T[c] / h);
    double sl = 0;
    for (long k = 0; k + lag < n; ++k) sl += (d.grid_value(c, k) - m) * (d.grid_value(c, k + lag) - m);
    const double rho = sl / (n - lag) / var;
    // Innovations of the exact recursion are i.i.d. N(0, 1).
    const double phi = std::exp(-h / T[c]), q = sigma[c] * std::sqrt(1 - phi * phi);
    double sw = 0, sww = 0, sw1 = 0, wprev = 0;
    for (long k = 1; k < n; ++k) {
      const double w = (d.grid_value(c, k) - mu[c] - phi * (d.grid_value(c, k - 1) - mu[c])) / q;
      sw += w;
      sww += w * w;
      if (k > 1) sw1 += w * wprev;
      wprev = w;
    }
    std::printf("[gauss_markov ch %d] mean err %.4f sigma, var/sigma^2 %.4f, corr(T) %.4f (e^-1 = %.4f), "
                "innovation var %.4f, lag-1 %.4f\n",
                c, (m - mu[c]) / sigma[c], var / (sigma[c] * sigma[c]), rho, std::exp(-1.0), sww / (n - 1),
                sw1 / (n - 2));
    // Standard errors for an OU record of length H: mean sigma sqrt(2T/H),
    // relative variance ~ sqrt(2T/H) (<= 0.014 here); tolerances ~ 4 s.e.
    const double se = std::sqrt(2 * T[c] / H);
    EXPECT_NEAR((m - mu[c]) / sigma[c], 0.0, 4 * se);
    EXPECT_NEAR(var / (sigma[c] * sigma[c]), 1.0, 4 * se);
    EXPECT_NEAR(rho, std::exp(-1.0), 4 * se);
    EXPECT_NEAR(sw / (n - 1), 0.0, 0.01);
    EXPECT_NEAR(sww / (n - 1), 1.0, 0.01);
    EXPECT_NEAR(sw1 / (n - 2), 0.0, 0.01);
  }
  // Between grid points (random times): the C1 interpolant keeps the variance to O(h/T).
  rng::Rng g(1, "times");
  double s = 0, ss = 0;
  const int m = 200000;
  for (int i = 0; i < m; ++i) {
    const double x = d.eval(g.uniform(0.0, H))[0] - mu[0];
    s += x;
    ss += x * x;
  }
  const double var_between = (ss / m - (s / m) * (s / m)) / (sigma[0] * sigma[0]);
  std::printf("[gauss_markov ch 0] var/sigma^2 at random times %.4f\n", var_between);
  EXPECT_NEAR(var_between, 1.0, 0.06);
}

TEST(RandomModelsGaussMarkov, ContinuousC1AndRateIsTheDerivative) {
  const auto d = make({{"type", "gauss_markov"}, {"horizon", 200.0}}, 42);
  const auto* gm = dynamic_cast<const GaussMarkovDisturbance*>(d.get());
  ASSERT_NE(gm, nullptr);
  const double h = gm->params().h;
  const Vec3 sigma = gm->params().sigma;
  // Grid values are hit exactly; no jumps in value or rate at grid points.
  for (long k = 1; k < 2000; k += 37) {
    const double tk = k * h;
    const double eps = 1e-9;
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(d->eval(tk)[c], gm->grid_value(c, k), 1e-9 * sigma[c]);
      EXPECT_NEAR(d->eval(tk + eps)[c], d->eval(tk - eps)[c], 1e-6 * sigma[c]);
      EXPECT_NEAR(d->rate(tk + eps)[c], d->rate(tk - eps)[c], 1e-5 * sigma[c] / h);
    }
  }
  std::vector<double> times;
  rng::Rng g(3, "times");
  for (int i = 0; i < 300; ++i) times.push_back(g.uniform(0.0, 200.0));
  expect_rate_matches_fd(*d, times, 1e-6, 1e-5, sigma / h);
  // Beyond the grid: held, C1 (end slopes 0).
  const double te = (gm->grid_size() - 1) * h;
  EXPECT_GE(te, 200.0);
  EXPECT_EQ(d->eval(te + 5.0), d->eval(te + 50.0));
  EXPECT_EQ(d->rate(te + 5.0), Vec3::Zero());
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(d->eval(te - 1e-9)[c], d->eval(te + 1e-9)[c], 1e-6 * sigma[c]);
    EXPECT_NEAR(d->rate(te - 1e-9)[c], 0.0, 1e-5 * sigma[c] / h);
    EXPECT_NEAR(d->rate(1e-9)[c], 0.0, 1e-5 * sigma[c] / h);
  }
  EXPECT_EQ(d->eval(-3.0), d->eval(0.0));
}

TEST(RandomModelsGaussMarkov, SeedHorizonAndStart) {
  const json j = {{"type", "gauss_markov"}};
  const auto a = make(j, 8, 100.0), b = make(j, 8, 100.0), c = make(j, 9, 100.0), longer = make(j, 8, 1000.0);
  bool differs = false;
  for (double t = 0; t < 100; t += 0.173) {
    EXPECT_EQ(a->eval(t), b->eval(t));
    EXPECT_EQ(a->eval(t), longer->eval(t)) << "a longer horizon extends the same realisation, t = " << t;
    differs = differs || a->eval(t) != c->eval(t);
  }
  EXPECT_TRUE(differs);
  EXPECT_EQ(dynamic_cast<const GaussMarkovDisturbance*>(a.get())->horizon(), 100.0);
  EXPECT_EQ(dynamic_cast<const GaussMarkovDisturbance*>(make(j, 8).get())->horizon(),
            GaussMarkovDisturbance::kDefaultHorizon);
  EXPECT_EQ(dynamic_cast<const GaussMarkovDisturbance*>(make({{"type", "gauss_markov"}, {"horizon", 50}}, 8, 100.0).get())
                ->horizon(),
            50.0);
  // to_json: parameters (horizon null stays null), rebuild repeats.
  const json out = a->to_json();
  EXPECT_TRUE(out["horizon"].is_null());
  EXPECT_EQ(out["type"], "gauss_markov");
  const auto r = make(out, 8, 100.0);
  for (double t = 0; t < 100; t += 0.71) EXPECT_EQ(a->eval(t), r->eval(t));
  // start = mean.
  const auto m = make({{"type", "gauss_markov"}, {"start", "mean"}, {"mu", {1.0, 2.0, 3.0}}}, 8, 10.0);
  EXPECT_EQ(m->eval(0.0), Vec3(1.0, 2.0, 3.0));
}

TEST(RandomModelsGaussMarkov, BadInputNamesTheKey) {
  EXPECT_NE(error_of({{"type", "gauss_markov"}, {"h", 0}}).find("disturbance.h"), std::string::npos);
  EXPECT_NE(error_of({{"type", "gauss_markov"}, {"T", {1, 0, 1}}}).find("disturbance.T"), std::string::npos);
  EXPECT_NE(error_of({{"type", "gauss_markov"}, {"sigma", {1, -1, 1}}}).find("disturbance.sigma"), std::string::npos);
  EXPECT_NE(error_of({{"type", "gauss_markov"}, {"start", "zero"}}).find("disturbance.start"), std::string::npos);
  EXPECT_NE(error_of({{"type", "gauss_markov"}, {"horizon", 1e9}, {"h", 1e-3}}).find("disturbance.horizon"),
            std::string::npos);
}

}  // namespace
}  // namespace usv
