// SPDX-License-Identifier: MIT
#include "rover/control/pwm_map.h"

#include <gtest/gtest.h>

using rover::control::PwmMap;

TEST(PwmMap, SeedPolynomialValues) {
  // MODEL.md section 4: V(55) = 3.29, V(80) = 5.024, V(150) = 7.565, V(255) = 10.014 V.
  const PwmMap map;
  EXPECT_NEAR(map.voltage(55.0f), 3.29f, 0.005f);
  EXPECT_NEAR(map.voltage(80.0f), 5.024f, 0.0005f);
  EXPECT_NEAR(map.voltage(150.0f), 7.565f, 0.0005f);
  EXPECT_NEAR(map.voltage(255.0f), 10.014f, 0.0005f);
}

TEST(PwmMap, DeadBandGivesZero) {
  const PwmMap map;
  EXPECT_EQ(map.voltage(0.0f), 0.0f);
  EXPECT_EQ(map.voltage(54.9f), 0.0f);
  EXPECT_GT(map.voltage(55.0f), 3.0f);
}

TEST(PwmMap, MonotoneAboveDeadBand) {
  const PwmMap map;
  float prev = map.voltage(55.0f);
  for (int u = 56; u <= 255; ++u) {
    const float v = map.voltage(static_cast<float>(u));
    EXPECT_GT(v, prev) << "at pwm " << u;
    prev = v;
  }
}

TEST(PwmMap, InverseRoundTripsWithinATenthOfACount) {
  const PwmMap map;
  for (int u = 55; u <= 255; ++u) {
    const float v = map.voltage(static_cast<float>(u));
    EXPECT_NEAR(map.pwm_for_voltage(v), static_cast<float>(u), 0.1f) << "at pwm " << u;
  }
}

TEST(PwmMap, InverseSaturates) {
  const PwmMap map;
  EXPECT_EQ(map.pwm_for_voltage(0.0f), 0.0f);
  EXPECT_EQ(map.pwm_for_voltage(map.min_voltage() * 0.5f), 0.0f);
  EXPECT_EQ(map.pwm_for_voltage(50.0f), 255.0f);
}

TEST(PwmMap, InverseBetweenWholeCountsWithinTheTableError) {
  // Fractional commands too: the inverse table's interpolation error is 0.07 counts here.
  const PwmMap map;
  for (int k = 0; k <= 2000; ++k) {
    const float u = 55.0f + 0.1f * static_cast<float>(k);
    EXPECT_NEAR(map.pwm_for_voltage(map.voltage(u)), u, 0.075f) << "at pwm " << u;
  }
}

TEST(PwmMap, LinearMapInvertsExactly) {
  rover::control::PwmMapParams p;
  p.dead_band_pwm = 20.0f;
  p.c4 = p.c3 = p.c2 = 0.0f;
  p.c1 = 0.04f;
  p.c0 = 0.0f;
  const PwmMap map(p);
  EXPECT_NEAR(map.min_voltage(), 0.8f, 1e-6f);
  EXPECT_NEAR(map.max_voltage(), 10.2f, 1e-5f);
  for (int u = 20; u <= 255; u += 5) {
    EXPECT_NEAR(map.pwm_for_voltage(0.04f * static_cast<float>(u)), static_cast<float>(u), 2e-3f) << u;
  }
  EXPECT_EQ(map.pwm_for_voltage(10.2f), 255.0f);
}
