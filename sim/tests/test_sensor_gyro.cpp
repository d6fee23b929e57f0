// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "rover/sensing/gyro.h"
#include "sim/sensors/sensor_suite.h"
#include "sim/tests/sensor_test_util.h"

using rover::app::SensorInputs;
using rover::sim::SensorFaults;
using rover::sim::SensorNoise;
using rover::sim::SensorSuite;
using rover::sim::World;
using rover::sim::testing::pose_at;
using rover::sim::testing::quiet_noise;

namespace {
// Raw samples of a robot turning at yaw_rate for duration_s, the suite ticked every 1 ms.
std::vector<int16_t> gyro_samples(SensorSuite* suite, double yaw_rate, double duration_s, uint64_t t0_us = 0) {
  std::vector<int16_t> raw;
  SensorInputs in;
  const uint64_t steps = static_cast<uint64_t>(std::llround(duration_s * 1000.0));
  for (uint64_t k = 0; k <= steps; ++k) {
    const uint64_t t = t0_us + k * 1000;
    suite->sample(t, pose_at(static_cast<double>(t) * 1e-6, 0.0, yaw_rate), 0, 0, false, 0, &in);
    if (in.gyro_fresh) raw.push_back(in.gyro_z_raw);
  }
  return raw;
}

double lsb_rad_s() { return static_cast<double>(rover::sensing::gyro_rad_s_per_lsb(rover::sensing::GyroRange::k250Dps)); }

double mean_of(const std::vector<int16_t>& v, size_t from = 1) {
  double s = 0;
  for (size_t i = from; i < v.size(); ++i) s += v[i];
  return s / static_cast<double>(v.size() - from);
}
}  // namespace

TEST(SensorGyro, RateScaleAndSignMatchTheFirmwareDefaults) {
  World world;
  SensorSuite suite(world, quiet_noise(), {}, 1);
  const auto raw = gyro_samples(&suite, 1.0, 1.0);
  // 100 Hz default rate: 101 samples over [0, 1] s including t = 0.
  EXPECT_EQ(raw.size(), 101u);
  rover::sensing::Gyro gyro;  // GyroParams defaults: +-250 deg/s, z up
  for (size_t i = 1; i < raw.size(); ++i) {
    EXPECT_NEAR(raw[i], 1.0 / lsb_rad_s(), 0.6);
    EXPECT_NEAR(static_cast<double>(gyro.update(raw[i])), 1.0, lsb_rad_s());
  }
  // A right turn reads negative.
  SensorSuite right(world, quiet_noise(), {}, 1);
  const auto neg = gyro_samples(&right, -0.5, 0.2);
  EXPECT_NEAR(neg.back(), -0.5 / lsb_rad_s(), 0.6);
}

TEST(SensorGyro, UpsideDownMountNegatesRaw) {
  World world;
  SensorNoise n = quiet_noise();
  n.gyro_z_sign = -1;
  SensorSuite suite(world, n, {}, 1);
  const auto raw = gyro_samples(&suite, 0.8, 0.2);
  rover::sensing::GyroParams p;
  p.z_sign = -1;
  rover::sensing::Gyro gyro(p);
  EXPECT_LT(raw.back(), 0);
  EXPECT_NEAR(static_cast<double>(gyro.update(raw.back())), 0.8, lsb_rad_s());
}

TEST(SensorGyro, BiasAndWhiteNoiseStatistics) {
  World world;
  SensorNoise n = quiet_noise();
  n.gyro_bias_rad_s = 0.01;
  n.gyro_noise_rad_s = 0.002;
  SensorSuite suite(world, n, {}, 11);
  const auto raw = gyro_samples(&suite, 0.0, 20.0);
  const double m = mean_of(raw);
  double s2 = 0;
  for (size_t i = 1; i < raw.size(); ++i) s2 += (raw[i] - m) * (raw[i] - m);
  const double sd = std::sqrt(s2 / static_cast<double>(raw.size() - 2));
  EXPECT_NEAR(m * lsb_rad_s(), 0.01, 0.0003);
  EXPECT_NEAR(sd * lsb_rad_s(), 0.002, 0.0002);
}

TEST(SensorGyro, QuantisedToIntegerLsb) {
  World world;
  SensorSuite suite(world, quiet_noise(), {}, 1);
  // 0.3 LSB of true rate rounds to 0; 0.7 LSB rounds to 1.
  EXPECT_EQ(gyro_samples(&suite, 0.3 * lsb_rad_s(), 0.1).back(), 0);
  SensorSuite s2(world, quiet_noise(), {}, 1);
  EXPECT_EQ(gyro_samples(&s2, 0.7 * lsb_rad_s(), 0.1).back(), 1);
}

TEST(SensorGyro, SaturatesAtInt16) {
  World world;
  SensorSuite suite(world, quiet_noise(), {}, 1);
  const auto raw = gyro_samples(&suite, 6.0, 0.1);  // 344 deg/s > 250 deg/s
  EXPECT_EQ(raw.back(), INT16_MAX);
  rover::sensing::Gyro gyro;
  gyro.update(raw.back());
  EXPECT_TRUE(gyro.saturated());
  SensorSuite s2(world, quiet_noise(), {}, 1);
  EXPECT_EQ(gyro_samples(&s2, -6.0, 0.1).back(), INT16_MIN);
}

TEST(SensorGyro, BiasRandomWalkGrowsLikeSqrtTime) {
  World world;
  SensorNoise n = quiet_noise();
  n.gyro_bias_walk_rad_s_sqrt_s = 0.001;
  double s2 = 0;
  const int runs = 40;
  for (int seed = 0; seed < runs; ++seed) {
    SensorSuite suite(world, n, {}, static_cast<uint64_t>(seed));
    gyro_samples(&suite, 0.0, 10.0);
    s2 += suite.truth().gyro_bias_rad_s * suite.truth().gyro_bias_rad_s;
  }
  // E[b^2] = q^2 T = 1e-5; 40 runs give a chi-square spread of about +-45 % (2 sigma).
  EXPECT_NEAR(s2 / runs, 1e-5, 0.5e-5);
  SensorSuite still(world, quiet_noise(), {}, 3);
  gyro_samples(&still, 0.0, 10.0);
  EXPECT_EQ(still.truth().gyro_bias_rad_s, 0.0);
}

TEST(SensorGyro, FreezeHoldsTheLastRawAndTheFirmwareNotices) {
  World world;
  SensorNoise n;  // defaults: noise keeps a live sensor changing
  SensorFaults f;
  f.gyro_freeze.push_back({1.0, 2.0});
  SensorSuite suite(world, n, f, 5);
  std::vector<int16_t> raw;
  std::vector<double> t;
  SensorInputs in;
  rover::sensing::Gyro gyro;
  bool frozen_in = false, frozen_after = true;
  for (uint64_t k = 0; k <= 3000; ++k) {
    suite.sample(k * 1000, pose_at(static_cast<double>(k) * 1e-3, 0.0, 0.3), 0, 0, false, 0, &in);
    if (!in.gyro_fresh) continue;
    gyro.update(in.gyro_z_raw);
    raw.push_back(in.gyro_z_raw);
    t.push_back(static_cast<double>(k) * 1e-3);
    if (std::fabs(t.back() - 1.9) < 1e-9) frozen_in = gyro.frozen();
    if (std::fabs(t.back() - 2.5) < 1e-9) frozen_after = gyro.frozen();
  }
  int16_t held = 0;
  bool have = false;
  int changes_outside = 0;
  for (size_t i = 1; i < raw.size(); ++i) {
    if (t[i] >= 1.0 && t[i] < 2.0) {
      if (!have) {
        held = raw[i - 1];  // the last sample before the window
        have = true;
      }
      EXPECT_EQ(raw[i], held);
    } else if (raw[i] != raw[i - 1]) {
      ++changes_outside;
    }
  }
  EXPECT_TRUE(have);
  EXPECT_TRUE(frozen_in);
  EXPECT_FALSE(frozen_after);
  EXPECT_GT(changes_outside, 150);
}
