// SPDX-License-Identifier: MIT
#include "rover/sensing/gyro.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

using rover::sensing::Gyro;
using rover::sensing::gyro_lsb_per_dps;
using rover::sensing::gyro_rad_s_per_lsb;
using rover::sensing::GyroBiasCalibrator;
using rover::sensing::GyroBiasCalibratorParams;
using rover::sensing::GyroParams;
using rover::sensing::GyroRange;

namespace {
constexpr double kRadPerDeg = 3.14159265358979323846 / 180.0;
}

TEST(Gyro, FullScaleSensitivities) {
  EXPECT_FLOAT_EQ(gyro_lsb_per_dps(GyroRange::k250Dps), 131.0f);
  EXPECT_FLOAT_EQ(gyro_lsb_per_dps(GyroRange::k500Dps), 65.5f);
  EXPECT_FLOAT_EQ(gyro_lsb_per_dps(GyroRange::k1000Dps), 32.8f);
  EXPECT_FLOAT_EQ(gyro_lsb_per_dps(GyroRange::k2000Dps), 16.4f);
  EXPECT_NEAR(gyro_rad_s_per_lsb(GyroRange::k250Dps), kRadPerDeg / 131.0, 1e-10);
}

TEST(Gyro, ScaleOfEachRange) {
  const GyroRange ranges[] = {GyroRange::k250Dps, GyroRange::k500Dps, GyroRange::k1000Dps, GyroRange::k2000Dps};
  const double lsb[] = {131.0, 65.5, 32.8, 16.4};
  for (int i = 0; i < 4; ++i) {
    GyroParams p;
    p.range = ranges[i];
    Gyro g(p);
    // 100 deg/s.
    const int16_t raw = static_cast<int16_t>(std::lround(100.0 * lsb[i]));
    EXPECT_NEAR(g.update(raw), 100.0 * kRadPerDeg, 1e-3 * 100.0 * kRadPerDeg) << i;
    EXPECT_NEAR(g.update(-raw), -100.0 * kRadPerDeg, 1e-3 * 100.0 * kRadPerDeg) << i;
  }
}

TEST(Gyro, CcwPositiveAndMountingSign) {
  Gyro up;  // chip z up: a left (CCW) turn reads positive LSB
  EXPECT_GT(up.update(1310), 0.0f);
  EXPECT_NEAR(up.rate_rad_s(), 10.0 * kRadPerDeg, 1e-6);
  GyroParams p;
  p.z_sign = -1;  // upside down
  Gyro down(p);
  EXPECT_NEAR(down.update(-1310), 10.0 * kRadPerDeg, 1e-6);
  EXPECT_LT(down.scale_rad_s_per_lsb(), 0.0f);
}

TEST(Gyro, BiasIsSubtractedInTheRobotFrame) {
  GyroParams p;
  p.bias_rad_s = 0.01f;
  Gyro g(p);
  EXPECT_NEAR(g.update(0), -0.01, 1e-7);
  g.set_bias_rad_s(-0.02f);
  EXPECT_FLOAT_EQ(g.bias_rad_s(), -0.02f);
  EXPECT_NEAR(g.update(131), kRadPerDeg + 0.02, 1e-6);
}

TEST(Gyro, SaturationFlagAtTheAdcLimits) {
  Gyro g;
  g.update(32767);
  EXPECT_TRUE(g.saturated());
  EXPECT_NEAR(g.rate_rad_s(), 32767.0 / 131.0 * kRadPerDeg, 1e-4);
  g.update(-32768);
  EXPECT_TRUE(g.saturated());
  g.update(32766);
  EXPECT_FALSE(g.saturated());
  g.update(-32767);
  EXPECT_FALSE(g.saturated());
}

TEST(Gyro, FrozenAfterRepeatedIdenticalSamples) {
  Gyro g;  // freeze_samples = 25
  for (int i = 0; i < 24; ++i) {
    g.update(-17);
    EXPECT_FALSE(g.frozen()) << i;
  }
  g.update(-17);
  EXPECT_TRUE(g.frozen());
  g.update(-16);
  EXPECT_FALSE(g.frozen());
  GyroParams off;
  off.freeze_samples = 0;
  Gyro never(off);
  for (int i = 0; i < 100; ++i) never.update(5);
  EXPECT_FALSE(never.frozen());
}

TEST(GyroBiasCalibrator, MeanOfSamplesAtRest) {
  GyroBiasCalibratorParams cp;
  cp.samples = 100;
  GyroBiasCalibrator cal(GyroParams(), cp);
  // Offset of -0.9 deg/s (-118 LSB) with +-3 LSB of noise; exact mean -118.
  const int16_t noise[] = {-3, 1, 2, -1, 0, 3, -2, 0};
  for (int i = 0; i < 99; ++i) {
    EXPECT_FALSE(cal.add(static_cast<int16_t>(-118 + noise[i % 8])));
  }
  // 99 samples: sum of noise over 99 = 12 full cycles (0) + first three (-3+1+2 = 0).
  EXPECT_TRUE(cal.add(-118));
  EXPECT_TRUE(cal.done());
  EXPECT_NEAR(cal.bias_rad_s(), -118.0 / 131.0 * kRadPerDeg, 1e-7);
  EXPECT_EQ(cal.restarts(), 0);
  // Later samples are ignored.
  cal.add(1000);
  EXPECT_NEAR(cal.bias_rad_s(), -118.0 / 131.0 * kRadPerDeg, 1e-7);
  // The calibrated bias zeroes the gyro at rest.
  GyroParams gp;
  gp.bias_rad_s = cal.bias_rad_s();
  Gyro g(gp);
  EXPECT_NEAR(g.update(-118), 0.0, 1e-7);
}

TEST(GyroBiasCalibrator, MotionRestartsTheRun) {
  GyroBiasCalibratorParams cp;
  cp.samples = 50;
  GyroBiasCalibrator cal(GyroParams(), cp);
  for (int i = 0; i < 30; ++i) cal.add(40);
  EXPECT_EQ(cal.count(), 30);
  cal.add(40 + 600);  // a 4.6 deg/s bump: the robot was moved
  EXPECT_EQ(cal.restarts(), 1);
  EXPECT_EQ(cal.count(), 1);
  // At rest again at a different reading: the mean covers only the new run.
  for (int i = 0; i < 48; ++i) EXPECT_FALSE(cal.add(640));
  EXPECT_TRUE(cal.add(640));
  EXPECT_NEAR(cal.bias_rad_s(), 640.0 / 131.0 * kRadPerDeg, 1e-6);
  cal.restart();
  EXPECT_FALSE(cal.done());
  EXPECT_EQ(cal.bias_rad_s(), 0.0f);
}

TEST(GyroBiasCalibrator, BiasUsesTheMountingSign) {
  GyroParams gp;
  gp.z_sign = -1;
  GyroBiasCalibratorParams cp;
  cp.samples = 10;
  GyroBiasCalibrator cal(gp, cp);
  for (int i = 0; i < 10; ++i) cal.add(131);
  ASSERT_TRUE(cal.done());
  EXPECT_NEAR(cal.bias_rad_s(), -kRadPerDeg, 1e-7);
  gp.bias_rad_s = cal.bias_rad_s();
  Gyro g(gp);
  EXPECT_NEAR(g.update(131), 0.0, 1e-7);
}
