// Sensor noise (plants/sensors.hpp): the sample mean and variance of every
// channel against its key within the sampling error, independence of the
// channels and of consecutive samples, the zero-order hold of the sample
// index, determinism across threads and evaluation order, and the keys.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <thread>
#include <vector>

#include "core/params.hpp"
#include "plants/sensors.hpp"

namespace usv {
namespace {

SensorParams noisy() {
  SensorParams p;
  p.position_std = 1.5;
  p.heading_std = 0.01;
  p.velocity_std = 0.05;
  p.rate_std = 2e-3;
  return p;
}

std::array<double, 6> channels(const VesselState& n) {
  return {n.eta[0], n.eta[1], n.eta[2], n.nu[0], n.nu[1], n.nu[2]};
}

TEST(Sensors, SampleMeanAndVarianceMatchTheKeys) {
  const SensorParams p = noisy();
  const SensorNoise noise(p, 2024, 0.1);
  ASSERT_TRUE(noise.on());
  const double sd[6] = {p.position_std, p.position_std, p.heading_std, p.velocity_std, p.velocity_std, p.rate_std};
  const long N = 200000;
  double s1[6] = {}, s2[6] = {}, cross = 0, lag = 0;
  std::array<double, 6> prev{};
  for (long k = 0; k < N; ++k) {
    const auto c = channels(noise.noise(k));
    for (int i = 0; i < 6; ++i) {
      s1[i] += c[i];
      s2[i] += c[i] * c[i];
    }
    cross += c[0] * c[1] / (sd[0] * sd[1]);
    if (k > 0) lag += c[3] * prev[3] / (sd[3] * sd[3]);
    prev = c;
  }
  // Independent normals: se(mean) = sd / sqrt(N), se(variance) = sd^2 sqrt(2 / N); 4 standard errors.
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(s1[i] / N, 0.0, 4 * sd[i] / std::sqrt(N)) << i;
    EXPECT_NEAR(s2[i] / N, sd[i] * sd[i], 4 * sd[i] * sd[i] * std::sqrt(2.0 / N)) << i;
  }
  // Channels and consecutive samples uncorrelated: se of a product of independent unit normals = 1/sqrt(N).
  EXPECT_NEAR(cross / N, 0.0, 4 / std::sqrt(N));
  EXPECT_NEAR(lag / (N - 1), 0.0, 4 / std::sqrt(N));
}

TEST(Sensors, NoiseIsHeldOverTheSamplePeriod) {
  const SensorNoise noise(noisy(), 1, 0.05);
  EXPECT_EQ(noise.sample_index(0.0), 0);
  EXPECT_EQ(noise.sample_index(0.049), 0);
  EXPECT_EQ(noise.sample_index(0.05), 1);
  // t = n dt, rounded: the time of sample n belongs to sample n.
  const double dt = 1e-3;
  for (long n = 0; n < 200000; n += 50) EXPECT_EQ(noise.sample_index(static_cast<double>(n) * dt), n / 50) << n;
  const SensorNoise every_step(noisy(), 1, dt);
  for (long n = 0; n < 200000; ++n) ASSERT_EQ(every_step.sample_index(static_cast<double>(n) * dt), n) << n;
}

TEST(Sensors, NoiseIsAFunctionOfSeedAndIndexAtAnyThreadCount) {
  const SensorNoise noise(noisy(), 99, 0.01);
  const long N = 4000;
  std::vector<std::array<double, 6>> serial(N);
  for (long k = 0; k < N; ++k) serial[k] = channels(noise.noise(k));
  // Four threads, each taking every fourth index backwards.
  std::vector<std::array<double, 6>> threaded(N);
  std::vector<std::thread> pool;
  for (int w = 0; w < 4; ++w)
    pool.emplace_back([&, w] {
      for (long k = N - 1 - w; k >= 0; k -= 4) threaded[k] = channels(noise.noise(k));
    });
  for (auto& t : pool) t.join();
  EXPECT_EQ(std::memcmp(serial.data(), threaded.data(), sizeof(serial[0]) * N), 0);
  // Another seed gives other numbers; a deviation changed leaves the other channels' values.
  const SensorNoise other(noisy(), 100, 0.01);
  EXPECT_NE(channels(other.noise(5))[0], serial[5][0]);
  SensorParams q = noisy();
  q.heading_std = 0;
  const SensorNoise no_heading(q, 99, 0.01);
  const auto c = channels(no_heading.noise(17));
  EXPECT_EQ(c[2], 0.0);
  EXPECT_EQ(c[0], serial[17][0]);
  EXPECT_EQ(c[5], serial[17][5]);
}

TEST(Sensors, MeasurementIsTruthPlusNoise) {
  VesselState x, n;
  x.eta = Vec3(1, 2, 3);
  x.nu = Vec3(4, 5, 6);
  n.eta = Vec3(0.5, -0.5, 0.25);
  n.nu = Vec3(-1, 1, 0.125);
  const VesselState y = measured(x, n);
  EXPECT_EQ(y.eta, Vec3(1.5, 1.5, 3.25));
  EXPECT_EQ(y.nu, Vec3(3, 6, 6.125));
}

TEST(Sensors, KeysAreCheckedAndOffByDefault) {
  const SensorParams d = read_params<SensorParams>(json::object(), "sensors", false);
  EXPECT_FALSE(d.on());
  EXPECT_TRUE(write_params(d)["sample_period"].is_null());
  for (const char* key : {"position_std", "heading_std", "velocity_std", "rate_std", "sample_period"}) {
    try {
      read_params<SensorParams>(json{{key, -1.0}}, "sensors", false);
      ADD_FAILURE() << key;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("sensors.") + key), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(read_params<SensorParams>(json{{"gps_std", 1.0}}, "sensors", false), InputError);
  EXPECT_THROW(read_params<SensorParams>(json{{"sample_period", 0.0}}, "sensors", false), InputError);
}

}  // namespace
}  // namespace usv
