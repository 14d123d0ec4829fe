// The random_sinusoids disturbance family and the SplitMix64 generator of
// core/random.hpp: moments, draws in their ranges, reproducibility from the seed,
// bad input. gauss_markov: random_gauss_markov_test.cpp; wave_spectrum and the
// scenarios of every family: random_wave_test.cpp.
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

// ---------------------------------------------------------------- generator

TEST(RandomModelsRng, SplitMix64MatchesReferenceVector) {
  // Vigna's splitmix64.c seeded with 1234567 (values reproduced by an
  // independent Python transcription of the same algorithm).
  rng::Rng g(1234567);
  const std::uint64_t expected[5] = {6457827717110365317ULL, 3203168211198807973ULL, 9817491932198370423ULL,
                                     4593380528125082431ULL, 16408922859458223821ULL};
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(rng::splitmix64_at(1234567, static_cast<std::uint64_t>(i)), expected[i]);
    EXPECT_EQ(g.next_u64(), expected[i]);
  }
  // derive_seed + FNV-1a, computed in Python: first output of stream ("gauss_markov", 1) of seed 7.
  EXPECT_EQ(rng::Rng(7, "gauss_markov", 1).next_u64(), 329640529573545819ULL);
}

TEST(RandomModelsRng, UniformAndNormalMoments) {
  rng::Rng g(2024, "test");
  const int n = 1000000;
  double su = 0, suu = 0, umin = 1, umax = 0, sz = 0, szz = 0, sz4 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = g.uniform();
    umin = std::min(umin, u);
    umax = std::max(umax, u);
    su += u;
    suu += u * u;
    const double z = g.normal();
    sz += z;
    szz += z * z;
    sz4 += z * z * z * z;
  }
  EXPECT_GE(umin, 0.0);
  EXPECT_LT(umax, 1.0);
  EXPECT_NEAR(su / n, 0.5, 0.002);
  EXPECT_NEAR(suu / n - 0.25, 1.0 / 12, 0.001);
  EXPECT_NEAR(sz / n, 0.0, 0.005);
  EXPECT_NEAR(szz / n, 1.0, 0.006);
  EXPECT_NEAR(sz4 / n, 3.0, 0.05);  // Gaussian kurtosis
  // below(n): range and balance.
  int counts[7] = {0};
  for (int i = 0; i < 70000; ++i) {
    const auto k = g.below(7);
    ASSERT_LT(k, 7u);
    ++counts[k];
  }
  for (int c : counts) EXPECT_NEAR(c, 10000, 500);
}

// ---------------------------------------------------------- random_sinusoids

TEST(RandomModelsSinusoids, DrawsLieInTheirRanges) {
  const json j = {{"type", "random_sinusoids"},
                  {"tau_du", {{"count", 50}, {"amplitude", {2.0, 3.0}}, {"omega", {0.1, 0.2}}}},
                  {"tau_dv", {{"count", 7}, {"amplitude", {5.0, 5.0}}, {"omega", {1.0, 4.0}}, {"bias", 10.0}}},
                  {"tau_dr", {{"count", 0}, {"bias", -3.0}}}};
  const auto d = make(j, 99);
  const auto* rs = dynamic_cast<const RandomSinusoidsDisturbance*>(d.get());
  ASSERT_NE(rs, nullptr);
  ASSERT_EQ(rs->terms(0).size(), 50u);
  ASSERT_EQ(rs->terms(1).size(), 7u);
  ASSERT_EQ(rs->terms(2).size(), 0u);
  double amp_min = 1e9, amp_max = -1e9;
  for (const auto& k : rs->terms(0)) {
    EXPECT_GE(k.amplitude, 2.0);
    EXPECT_LT(k.amplitude, 3.0);
    EXPECT_GE(k.omega, 0.1);
    EXPECT_LT(k.omega, 0.2);
    EXPECT_GE(k.phase, 0.0);
    EXPECT_LT(k.phase, 2 * kPi);
    amp_min = std::min(amp_min, k.amplitude);
    amp_max = std::max(amp_max, k.amplitude);
  }
  EXPECT_LT(amp_min, 2.2);  // 50 draws spread over the range
  EXPECT_GT(amp_max, 2.8);
  for (const auto& k : rs->terms(1)) {
    EXPECT_EQ(k.amplitude, 5.0);
    EXPECT_GE(k.omega, 1.0);
    EXPECT_LT(k.omega, 4.0);
  }
  EXPECT_EQ(d->eval(12.3)[2], -3.0);
  EXPECT_EQ(d->rate(12.3)[2], 0.0);
  // Mean over a long window -> bias.
  double s = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) s += d->eval(0.05 * i)[1];
  EXPECT_NEAR(s / n, 10.0, 0.1);
}

TEST(RandomModelsSinusoids, DefaultsBracketEq50AndSeedDeterminesTheSignal) {
  const json j = {{"type", "random_sinusoids"}};
  const auto a = make(j, 5), b = make(j, 5), c = make(j, 6);
  const auto* rs = dynamic_cast<const RandomSinusoidsDisturbance*>(a.get());
  ASSERT_NE(rs, nullptr);
  const double lo[3] = {0.5e5, 0.5e4, 0.5e6}, hi[3] = {1.5e5, 1.5e4, 1.5e6};
  for (int ch = 0; ch < 3; ++ch) {
    ASSERT_EQ(rs->terms(ch).size(), 2u);
    for (const auto& k : rs->terms(ch)) {
      EXPECT_GE(k.amplitude, lo[ch]);
      EXPECT_LT(k.amplitude, hi[ch]);
    }
  }
  bool differs = false;
  for (double t = 0; t < 100; t += 0.37) {
    EXPECT_EQ(a->eval(t), b->eval(t));
    EXPECT_EQ(a->rate(t), b->rate(t));
    differs = differs || a->eval(t) != c->eval(t);
  }
  EXPECT_TRUE(differs);
  expect_rate_matches_fd(*a, {0.0, 1.234, 17.0, 55.5, 99.9}, 1e-4, 1e-6, Vec3(1e5, 1e4, 1e6));
}

TEST(RandomModelsSinusoids, ToJsonWritesParametersAndRepeatsTheRun) {
  const json j = {{"type", "random_sinusoids"}, {"tau_dv", {{"count", 3}, {"omega", {0.2, 0.3}}}}};
  const auto a = make(j, 77);
  const json out = a->to_json();
  EXPECT_EQ(out["type"], "random_sinusoids");
  EXPECT_EQ(out["tau_dv"]["count"], 3);
  EXPECT_EQ(out["tau_dv"]["omega"], json({0.2, 0.3}));
  EXPECT_EQ(out["tau_du"]["amplitude"], json({0.5e5, 1.5e5}));
  EXPECT_FALSE(out["tau_dv"].contains("terms"));  // parameters, not draws
  const auto b = make(out, 77);
  for (double t = 0; t < 50; t += 0.9) EXPECT_EQ(a->eval(t), b->eval(t));
  // Growing count keeps the first draws.
  const auto c = make({{"type", "random_sinusoids"}, {"tau_dv", {{"count", 5}, {"omega", {0.2, 0.3}}}}}, 77);
  const auto* ra = dynamic_cast<const RandomSinusoidsDisturbance*>(a.get());
  const auto* rc = dynamic_cast<const RandomSinusoidsDisturbance*>(c.get());
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(ra->terms(1)[k].amplitude, rc->terms(1)[k].amplitude);
    EXPECT_EQ(ra->terms(1)[k].phase, rc->terms(1)[k].phase);
  }
}

TEST(RandomModelsSinusoids, BadInputNamesTheKey) {
  EXPECT_NE(error_of({{"type", "random_sinusoids"}, {"tau_du", {{"amplitude", {3.0, 1.0}}}}})
                .find("disturbance.tau_du.amplitude"),
            std::string::npos);
  EXPECT_NE(error_of({{"type", "random_sinusoids"}, {"tau_dr", {{"omega", {1.0}}}}}).find("disturbance.tau_dr.omega"),
            std::string::npos);
  EXPECT_NE(error_of({{"type", "random_sinusoids"}, {"tau_dv", {{"count", -1}}}}).find("disturbance.tau_dv.count"),
            std::string::npos);
  EXPECT_NE(error_of({{"type", "random_sinusoids"}, {"tau_dv", {{"scale", 2}}}}).find("disturbance.tau_dv.scale"),
            std::string::npos);
  EXPECT_NE(error_of({{"type", "random_sinusoids"}, {"bogus", 1}}).find("disturbance.bogus"), std::string::npos);
}

}  // namespace
}  // namespace usv
