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
