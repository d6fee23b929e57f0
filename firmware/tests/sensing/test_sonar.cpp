// SPDX-License-Identifier: MIT
#include "rover/sensing/sonar.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

using rover::math::Vec2;
using rover::sensing::seed_sonar_params;
using rover::sensing::sonar_echo_us;
using rover::sensing::sonar_reading;
using rover::sensing::sonar_world_point;
using rover::sensing::SonarGeometry;
using rover::sensing::SonarId;
using rover::sensing::SonarParams;
using rover::sensing::SonarStatus;

namespace {
constexpr double kPi = 3.14159265358979323846;
}

TEST(Sonar, RangeIsHalfTheRoundTrip) {
  // 1 m at 343 m/s: 2 / 343 s = 5830.9 us.
  const auto r = sonar_reading(5831);
  EXPECT_EQ(r.status, SonarStatus::kOk);
  EXPECT_TRUE(r.valid());
  EXPECT_NEAR(r.range_m, 5831e-6 * 343.0 / 2.0, 1e-6);
  EXPECT_NEAR(sonar_reading(1000).range_m, 0.1715, 1e-6);
}

TEST(Sonar, SeedConversionIs0034CmPerMicrosecondHalved) {
  // Seed I.B.4: distance[cm] = time[us] * 0.034 / 2, no limits.
  const SonarParams seed = seed_sonar_params();
  const auto r = sonar_reading(30000, seed);
  EXPECT_EQ(r.status, SonarStatus::kOk);
  EXPECT_NEAR(r.range_m * 100.0f, 30000 * 0.034 / 2.0, 1e-3);
  EXPECT_EQ(sonar_reading(50, seed).status, SonarStatus::kOk);
  EXPECT_EQ(sonar_reading(0, seed).status, SonarStatus::kNoEcho);
}

TEST(Sonar, RoundTripThroughEchoTime) {
  for (double range = 0.02; range <= 4.0; range += 0.0137) {
    const uint32_t echo = sonar_echo_us(static_cast<float>(range));
    const auto r = sonar_reading(echo);
    ASSERT_EQ(r.status, SonarStatus::kOk) << range;
    // One microsecond of echo is 0.17 mm.
    ASSERT_NEAR(r.range_m, range, 343.0e-6 / 2.0 * 0.5 + 1e-6) << range;
  }
  EXPECT_EQ(sonar_echo_us(0.0f), 0u);
  EXPECT_EQ(sonar_echo_us(-1.0f), 0u);
  EXPECT_EQ(sonar_echo_us(NAN), 0u);
}

TEST(Sonar, LimitsAndStatuses) {
  const SonarParams p;
  EXPECT_EQ(sonar_reading(0).status, SonarStatus::kNoEcho);
  EXPECT_FALSE(sonar_reading(0).valid());
  EXPECT_EQ(sonar_reading(0).range_m, 0.0f);
  // 2 cm is 116.6 us: 116 us is too close, 117 us is in range.
  EXPECT_EQ(sonar_reading(116).status, SonarStatus::kTooClose);
  EXPECT_EQ(sonar_reading(117).status, SonarStatus::kOk);
  EXPECT_GT(sonar_reading(116).range_m, 0.019f);  // still reported
  // 4 m is 23323.6 us but the 23300 us timeout comes first with the defaults.
  EXPECT_EQ(sonar_reading(23299).status, SonarStatus::kOk);
  EXPECT_EQ(sonar_reading(23300).status, SonarStatus::kTimeout);
  EXPECT_EQ(sonar_reading(38000).status, SonarStatus::kTimeout);  // the module's no-target pulse
  EXPECT_FALSE(sonar_reading(38000).valid());
  // With a longer timeout, beyond 4 m is "too far".
  SonarParams longer = p;
  longer.timeout_us = 60000;
  EXPECT_EQ(sonar_reading(23320, longer).status, SonarStatus::kOk);
  EXPECT_EQ(sonar_reading(23330, longer).status, SonarStatus::kTooFar);
  EXPECT_NEAR(sonar_reading(23330, longer).range_m, 4.0011, 1e-3);
}

TEST(Sonar, SpeedOfSoundFromTemperature) {
  EXPECT_NEAR(rover::sensing::speed_of_sound_m_s(20.0f), 343.2, 0.2);
  EXPECT_NEAR(rover::sensing::speed_of_sound_m_s(0.0f), 331.3, 1e-3);
  EXPECT_LT(rover::sensing::speed_of_sound_m_s(-10.0f), rover::sensing::speed_of_sound_m_s(0.0f));
}

TEST(Sonar, DefaultGeometryIsTheSeeds) {
  const SonarGeometry g;
  EXPECT_FLOAT_EQ(g.mount(SonarId::kLeft).x_m, 0.11f);
  EXPECT_FLOAT_EQ(g.mount(SonarId::kLeft).y_m, 0.025f);
  EXPECT_NEAR(g.mount(SonarId::kLeft).yaw_rad, kPi / 6.0, 1e-7);
  EXPECT_FLOAT_EQ(g.mount(SonarId::kRight).y_m, -0.025f);
  EXPECT_NEAR(g.mount(SonarId::kRight).yaw_rad, -kPi / 6.0, 1e-7);
  EXPECT_FLOAT_EQ(g.mount(SonarId::kMiddle).x_m, 0.11f);
  EXPECT_FLOAT_EQ(g.mount(SonarId::kMiddle).y_m, 0.0f);
  EXPECT_FLOAT_EQ(g.mount(SonarId::kMiddle).yaw_rad, 0.0f);
}

TEST(Sonar, WorldPointAtTheOriginFacingEast) {
  const SonarGeometry g;
  const Vec2 m = sonar_world_point(g, SonarId::kMiddle, 0.0f, 0.0f, 0.0f, 1.0f);
  EXPECT_NEAR(m.x, 1.11, 1e-6);
  EXPECT_NEAR(m.y, 0.0, 1e-6);
  const Vec2 l = sonar_world_point(g, SonarId::kLeft, 0.0f, 0.0f, 0.0f, 1.0f);
  EXPECT_NEAR(l.x, 0.11 + std::cos(kPi / 6.0), 1e-6);
  EXPECT_NEAR(l.y, 0.025 + 0.5, 1e-6);
  const Vec2 r = sonar_world_point(g, SonarId::kRight, 0.0f, 0.0f, 0.0f, 1.0f);
  EXPECT_NEAR(r.x, 0.11 + std::cos(kPi / 6.0), 1e-6);
  EXPECT_NEAR(r.y, -0.025 - 0.5, 1e-6);
}

TEST(Sonar, WorldPointFollowsThePose) {
  // MODEL.md section 13, q = p + Rot(phi) s + d (cos(phi + g), sin(phi + g)), in double.
  const SonarGeometry g;
  const double poses[][3] = {{0.0, 0.0, kPi / 2.0}, {2.0, -1.0, kPi}, {-0.5, 3.0, -2.2}, {1.0, 1.0, 0.7}};
  const SonarId ids[] = {SonarId::kLeft, SonarId::kMiddle, SonarId::kRight};
  for (const auto& pose : poses) {
    for (SonarId id : ids) {
      const auto& mount = g.mount(id);
      const double sx = mount.x_m, sy = mount.y_m, sg = mount.yaw_rad;
      const double d = 0.8;
      const double c = std::cos(pose[2]), sn = std::sin(pose[2]);
      const double qx = pose[0] + c * sx - sn * sy + d * std::cos(pose[2] + sg);
      const double qy = pose[1] + sn * sx + c * sy + d * std::sin(pose[2] + sg);
      const Vec2 q = sonar_world_point(g, id, static_cast<float>(pose[0]), static_cast<float>(pose[1]),
                                       static_cast<float>(pose[2]), static_cast<float>(d));
      EXPECT_NEAR(q.x, qx, 2e-6);
      EXPECT_NEAR(q.y, qy, 2e-6);
    }
  }
  // Facing north, the middle sonar's point is straight north of the robot, the left one to the west.
  const Vec2 m = sonar_world_point(g, SonarId::kMiddle, 0.0f, 0.0f, static_cast<float>(kPi / 2.0), 1.0f);
  EXPECT_NEAR(m.x, 0.0, 1e-6);
  EXPECT_NEAR(m.y, 1.11, 1e-6);
  const Vec2 l = sonar_world_point(g, SonarId::kLeft, 0.0f, 0.0f, static_cast<float>(kPi / 2.0), 1.0f);
  EXPECT_LT(l.x, -0.5);
}

TEST(Sonar, ZeroRangeIsTheSonarItself) {
  const SonarGeometry g;
  const Vec2 q = sonar_world_point(g, SonarId::kLeft, 1.0f, 2.0f, static_cast<float>(kPi), 0.0f);
  EXPECT_NEAR(q.x, 1.0 - 0.11, 1e-6);
  EXPECT_NEAR(q.y, 2.0 - 0.025, 1e-6);
}
