// The wave_spectrum disturbance family: spectral density, significant wave
// height, force magnitudes, the table against the exact sum, rate(t) = d/dt eval(t),
// seeds and bad input; and each random family run from a scenario.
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

// ------------------------------------------------------------- wave_spectrum

TEST(RandomModelsWave, SpectralDensityMatchesIndependentValues) {
  // hs 2 m, tp 7 s, gamma 3.3: values from numpy (DNV-RP-C205 sec. 3.5.5 formulas).
  WaveSpectrumParams j;
  WaveSpectrumParams pm;
  pm.spectrum = "pm";
  const double w[6] = {0.6, 0.85, 2 * kPi / 7.0, 1.0, 1.5, 2.5};
  const double sj[6] = {0.013098887349109913, 0.62236551440274568, 0.86549963998110657,
                        0.40441867400625975,  0.059836517546162885, 0.005349448473182675};
  const double sp[6] = {0.019926662531322106, 0.38643563205375758, 0.39898822809858764,
                        0.36045321116252133,  0.09102767295089971,  0.0081379710259605192};
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(j.density(w[i]), sj[i], 1e-12 * sj[i] + 1e-15) << w[i];
    EXPECT_NEAR(pm.density(w[i]), sp[i], 1e-12 * sp[i] + 1e-15) << w[i];
  }
}

TEST(RandomModelsWave, SignificantWaveHeightFromTheRealisedElevation) {
  // For a fixed seed the ratio realised / target Hs does not depend on hs (the
  // a_i scale with hs); cases vary spectrum, seed and peak period.
  struct Case {
    const char* spectrum;
    std::uint64_t seed;
    double hs, tp;
  };
  const Case cases[] = {{"jonswap", 1, 2.0, 7.0}, {"jonswap", 2, 2.0, 7.0}, {"jonswap", 3, 4.0, 10.0},
                        {"pm", 1, 2.0, 7.0},      {"pm", 2, 1.0, 5.5},      {"pm", 3, 4.0, 10.0}};
  for (const Case& k : cases) {
    WaveSpectrumParams p;
    p.spectrum = k.spectrum;
    p.hs = k.hs;
    p.tp = k.tp;
    p.table_step = 0.0;  // elevation() does not use the table anyway
    const WaveSpectrumDisturbance d(p, k.seed);
    const double hs_m0 = 4 * std::sqrt(d.realised_m0());
    // Three hours sampled at 0.25 s.
    const int n = 43200;
    double s = 0, ss = 0;
    for (int i = 0; i < n; ++i) {
      const double z = d.elevation(0.25 * i);
      s += z;
      ss += z * z;
    }
    const double var = ss / n - (s / n) * (s / n);
    const double hs_sample = 4 * std::sqrt(var);
    std::printf("[wave %s seed %llu hs %.1f] Hs from sum a^2/2: %.4f (%+.2f %%), from 3 h elevation: %.4f "
                "(%+.2f %%)\n",
                k.spectrum, static_cast<unsigned long long>(k.seed), k.hs, hs_m0, 100 * (hs_m0 / k.hs - 1), hs_sample,
                100 * (hs_sample / k.hs - 1));
    EXPECT_NEAR(hs_m0 / k.hs, 1.0, 0.01);
    EXPECT_NEAR(hs_sample / k.hs, 1.0, 0.04);
  }
}

TEST(RandomModelsWave, DefaultForcesAreOfTheOrderOfEq50) {
  const auto d = make({{"type", "wave_spectrum"}}, 11, 3600.0);
  const auto* w = dynamic_cast<const WaveSpectrumDisturbance*>(d.get());
  ASSERT_NE(w, nullptr);
  const Vec3 rms = w->force_rms();
  std::printf("[wave default] force RMS %.3g N, %.3g N, %.3g N m; Hs %.4f m\n", rms[0], rms[1], rms[2],
              4 * std::sqrt(w->realised_m0()));
  EXPECT_GT(rms[0], 5e4);
  EXPECT_LT(rms[0], 2e5);
  EXPECT_GT(rms[1], 1e4);
  EXPECT_LT(rms[1], 1e5);
  EXPECT_GT(rms[2], 5e5);
  EXPECT_LT(rms[2], 2e6);
  // The sample RMS of eval() over an hour agrees with the component sum.
  Vec3 ss = Vec3::Zero();
  const int n = 36000;
  for (int i = 0; i < n; ++i) ss += d->eval(0.1 * i).cwiseAbs2();
  const Vec3 sample_rms = (ss / n).cwiseSqrt();
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(sample_rms[c] / rms[c], 1.0, 0.05) << c;
}

TEST(RandomModelsWave, TableMatchesTheExactSumAndRateIsTheDerivative) {
  for (double speed : {0.0, 10.0}) {
    const auto d = make({{"type", "wave_spectrum"}, {"speed", speed}}, 21, 300.0);
    const auto* w = dynamic_cast<const WaveSpectrumDisturbance*>(d.get());
    ASSERT_NE(w, nullptr);
    ASSERT_GT(w->table_step(), 0.0);
    EXPECT_GT(w->table_end(), 300.0);
    const Vec3 rms = w->force_rms();
    const Vec3 rate_scale = rms * w->max_encounter_frequency();
    rng::Rng g(5, "times");
    double max_e = 0, max_r = 0;
    std::vector<double> times;
    for (int i = 0; i < 2000; ++i) {
      const double t = g.uniform(0.0, 300.0);
      times.push_back(t);
      const Vec3 e = d->eval(t) - w->eval_exact(t), r = d->rate(t) - w->rate_exact(t);
      for (int c = 0; c < 3; ++c) {
        max_e = std::max(max_e, std::fabs(e[c]) / rms[c]);
        max_r = std::max(max_r, std::fabs(r[c]) / rate_scale[c]);
      }
    }
    std::printf("[wave table, speed %.0f] h_tab %.4f s, max |eval - exact| / RMS %.2e, max |rate - exact| / "
                "(RMS w_max) %.2e\n",
                speed, w->table_step(), max_e, max_r);
    EXPECT_LT(max_e, 2e-5);
    EXPECT_LT(max_r, 5e-4);
    expect_rate_matches_fd(*d, std::vector<double>(times.begin(), times.begin() + 200), 1e-6, 1e-6, rate_scale);
    // No jumps at table nodes.
    for (int j = 1; j < 3000; j += 97) {
      const double tj = j * w->table_step();
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(d->eval(tj + 1e-9)[c], d->eval(tj - 1e-9)[c], 1e-7 * rms[c]);
        EXPECT_NEAR(d->rate(tj + 1e-9)[c], d->rate(tj - 1e-9)[c], 1e-6 * rate_scale[c]);
      }
    }
    // Beyond the table: the exact sum.
    EXPECT_EQ(d->eval(400.0), w->eval_exact(400.0));
    expect_rate_matches_fd(*d, {350.0, 1000.0}, 1e-6, 1e-6, rate_scale);
  }
  // table_step 0: exact everywhere.
  const auto e = make({{"type", "wave_spectrum"}, {"table_step", 0}}, 21, 300.0);
  const auto* we = dynamic_cast<const WaveSpectrumDisturbance*>(e.get());
  EXPECT_EQ(e->eval(12.345), we->eval_exact(12.345));
  expect_rate_matches_fd(*e, {0.5, 12.345, 77.7}, 1e-6, 1e-6, we->force_rms() * we->max_encounter_frequency());
}

TEST(RandomModelsWave, ForceModelLimitsAndSymmetries) {
  // One long wave: surge -> rho g k a (L B T_d) cos(chi) (Froude-Krylov long-wave limit).
  WaveSpectrumParams p;
  p.N = 1;
  p.omega_min = 0.2;
  p.omega_max = 0.2001;
  p.beta = 0.0;  // following sea for heading 0
  p.gain = Vec3(1, 1, 1);
  p.frequencies = "equal";
  p.table_step = 0.0;
  const WaveSpectrumDisturbance d(p, 1);
  const auto& c = d.components()[0];
  const double expected = p.rho * p.g * c.k * c.amplitude * p.length * p.beam * p.draft;
  EXPECT_NEAR(std::fabs(c.s[0]) / expected, 1.0, 0.01);
  EXPECT_NEAR(c.s[1], 0.0, 1e-9 * expected);
  EXPECT_NEAR(c.c[2], 0.0, 1e-9 * expected);
  // Head sea (chi = pi): sway and yaw vanish; beam sea (chi = pi/2): surge and yaw vanish.
  WaveSpectrumParams head;
  head.beta = kPi;
  head.table_step = 0.0;
  const WaveSpectrumDisturbance dh(head, 4);
  const Vec3 rh = dh.force_rms();
  EXPECT_GT(rh[0], 1e4);
  EXPECT_LT(rh[1], 1e-6 * rh[0]);
  EXPECT_LT(rh[2], 1e-6 * rh[0]);
  WaveSpectrumParams beam = head;
  beam.beta = kPi / 2 + 0.3;
  beam.heading = 0.3;  // chi = pi/2: only the difference matters
  const WaveSpectrumDisturbance db(beam, 4);
  const Vec3 rb = db.force_rms();
  EXPECT_GT(rb[1], 1e4);
  EXPECT_LT(rb[0], 1e-6 * rb[1]);
  EXPECT_LT(rb[2], 1e-6 * rb[1] * p.length);
  // Encounter frequency: head sea at speed U raises it by k U.
  WaveSpectrumParams fast = head;
  fast.speed = 5.0;
  const WaveSpectrumDisturbance df(fast, 4);
  for (const auto& w : df.components()) EXPECT_NEAR(w.omega_e, w.omega + w.k * 5.0, 1e-12 * w.omega_e);
  // Elevation and phases do not depend on the force model keys.
  for (double t : {0.0, 3.3, 100.0}) EXPECT_EQ(dh.elevation(t), df.elevation(t));
}

TEST(RandomModelsWave, SeedDeterminesTheRealisation) {
  const json j = {{"type", "wave_spectrum"}};
  const auto a = make(j, 100, 100.0), b = make(j, 100, 100.0), c = make(j, 101, 100.0);
  bool differs = false;
  for (double t = 0; t < 100; t += 0.31) {
    EXPECT_EQ(a->eval(t), b->eval(t));
    EXPECT_EQ(a->rate(t), b->rate(t));
    differs = differs || a->eval(t) != c->eval(t);
  }
  EXPECT_TRUE(differs);
  const auto r = make(a->to_json(), 100, 100.0);
  for (double t = 0; t < 100; t += 0.77) EXPECT_EQ(a->eval(t), r->eval(t));
  EXPECT_EQ(a->to_json()["hs"], 2.0);
  EXPECT_FALSE(a->to_json().contains("components"));
}

TEST(RandomModelsWave, BadInputNamesTheKey) {
  EXPECT_NE(error_of({{"type", "wave_spectrum"}, {"hs", -1}}).find("disturbance.hs"), std::string::npos);
  EXPECT_NE(error_of({{"type", "wave_spectrum"}, {"spectrum", "bretschneider"}}).find("disturbance.spectrum"),
            std::string::npos);
  EXPECT_NE(error_of({{"type", "wave_spectrum"}, {"gamma", 0.5}}).find("disturbance.gamma"), std::string::npos);
  EXPECT_NE(error_of({{"type", "wave_spectrum"}, {"N", 0}}).find("disturbance.N"), std::string::npos);
  EXPECT_NE(error_of({{"type", "wave_spectrum"}, {"omega_min", 3.0}, {"omega_max", 2.0}}).find("disturbance.omega_max"),
            std::string::npos);
  EXPECT_NE(error_of({{"type", "wave_spectrum"}, {"table_step", 1.0}}).find("disturbance.table_step"),
            std::string::npos);
}

// --------------------------------------------------------------- scenarios

TEST(RandomModelsScenario, EachFamilyRunsFromAScenarioAndRepeatsFromItsResolvedForm) {
  for (const char* type : {"random_sinusoids", "gauss_markov", "wave_spectrum"}) {
    const json base = test::with(test::paper_scenario("paper_circle"),
                                 {std::string("disturbance.type=") + type, "simulation.seed=12345"});
    const Scenario s = build_scenario(base);
    const Scenario again = build_scenario(s.resolved());
    const Scenario other = build_scenario(test::with(base, {"simulation.seed=12346"}));
    bool differs = false;
    for (double t = 0; t <= s.sim.t_final; t += 0.5) {
      EXPECT_EQ(s.disturbance->eval(t), again.disturbance->eval(t)) << type << " t = " << t;
      differs = differs || s.disturbance->eval(t) != other.disturbance->eval(t);
    }
    EXPECT_TRUE(differs) << type;
    EXPECT_EQ(s.resolved()["disturbance"]["type"], type);
  }
}

}  // namespace
}  // namespace usv
