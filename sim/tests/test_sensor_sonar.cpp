// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <cmath>

#include "rover/sensing/sonar.h"
#include "sim/sensors/sensor_suite.h"
#include "sim/tests/sensor_test_util.h"

using rover::app::SensorInputs;
using rover::sensing::SonarStatus;
using rover::sensing::sonar_reading;
using rover::sim::Box;
using rover::sim::Circle;
using rover::sim::PlantState;
using rover::sim::SensorFaults;
using rover::sim::SensorNoise;
using rover::sim::SensorSuite;
using rover::sim::Wall;
using rover::sim::World;
using rover::sim::testing::quiet_noise;

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr int kLeft = 0, kMiddle = 1, kRight = 2;
// What the HAL reports for the module's 38 ms no-target pulse (hal::EchoTimerParams::max_pulse_us).
constexpr uint32_t kNoTarget = 30000;

// Wall across the robot's path, `d` metres ahead of the sonars' face line (x = 0.11).
World wall_ahead(double d) {
  World w;
  w.walls.push_back(Wall{0.11 + d, -5.0, 0.11 + d, 5.0});
  return w;
}

struct Echo {
  bool fresh{false};
  uint32_t echo_us{0};
  uint64_t at_us{0};
};

// Start the suite at t = 0, ask for sonar `id` at the tick at t = 0 (fires then), and tick every
// 1 ms until its measurement completes (or 60 ms).
Echo ping(SensorSuite* suite, int id, const PlantState& pose = PlantState(), uint64_t t0_us = 0) {
  SensorInputs in;
  suite->sample(t0_us, pose, 0, 0, false, 0, &in);
  Echo e;
  for (uint64_t t = t0_us + 1000; t <= t0_us + 60000; t += 1000) {
    suite->sample(t, pose, 0, 0, t == t0_us + 1000, id, &in);
    for (int k = 0; k < 3; ++k) {
      if (k != id) {
        EXPECT_FALSE(in.echo_fresh[k]);
      }
    }
    if (in.echo_fresh[id]) {
      e.fresh = true;
      e.echo_us = in.echo_us[id];
      e.at_us = t;
      return e;
    }
  }
  return e;
}

double range_of(const Echo& e) { return static_cast<double>(sonar_reading(e.echo_us).range_m); }
}  // namespace

TEST(SensorSonar, HeadOnWallEchoAndTiming) {
  const World w = wall_ahead(1.0);
  SensorSuite suite(w, quiet_noise(), {}, 1);
  const Echo e = ping(&suite, kMiddle);
  ASSERT_TRUE(e.fresh);
  EXPECT_NEAR(static_cast<double>(e.echo_us), 2.0 / 343.0 * 1e6, 1.0);
  EXPECT_EQ(e.echo_us, rover::sensing::sonar_echo_us(1.0f));
  // Fired at t = 0, the echo line falls at 450 us + 5831 us: first seen by the tick at 7 ms.
  EXPECT_EQ(e.at_us, 7000u);
  EXPECT_EQ(sonar_reading(e.echo_us).status, SonarStatus::kOk);
  EXPECT_NEAR(range_of(e), 1.0, 1e-3);
}

TEST(SensorSonar, MatchesIdealEchoAndSideMounts) {
  const World w = wall_ahead(1.0);
  SensorSuite suite(w, quiet_noise(), {}, 2);
  double r = 0;
  // Left sonar looks 30 deg left: its nearest ray is the cone's right edge, 15 deg off the wall normal.
  EXPECT_GT(suite.ideal_echo_us(kLeft, 0, 0, 0, &r), 0u);
  EXPECT_NEAR(r, 1.0 / std::cos(15 * kDeg), 1e-6);  // the mount yaw is a float
  const Echo e = ping(&suite, kLeft);
  EXPECT_NEAR(range_of(e), 1.0 / std::cos(15 * kDeg), 2e-3);
  SensorSuite s2(w, quiet_noise(), {}, 2);
  EXPECT_NEAR(range_of(ping(&s2, kRight)), 1.0 / std::cos(15 * kDeg), 2e-3);
}

TEST(SensorSonar, NothingInRangeGivesTheNoTargetPulse) {
  World empty;
  SensorSuite suite(empty, quiet_noise(), {}, 3);
  const Echo e = ping(&suite, kMiddle);
  ASSERT_TRUE(e.fresh);
  EXPECT_EQ(e.echo_us, kNoTarget);
  EXPECT_EQ(e.at_us, 31000u);  // 450 us + 30 ms
  SensorNoise whole = quiet_noise();
  whole.sonar_max_pulse_us = 0;  // a HAL that waits for the module's whole pulse
  SensorSuite s0(empty, whole, {}, 3);
  const Echo e0 = ping(&s0, kMiddle);
  EXPECT_EQ(e0.echo_us, 38000u);
  EXPECT_EQ(e0.at_us, 39000u);
  EXPECT_EQ(sonar_reading(e.echo_us).status, SonarStatus::kTimeout);
  const World far = wall_ahead(4.2);
  SensorSuite s2(far, quiet_noise(), {}, 3);
  EXPECT_EQ(sonar_reading(ping(&s2, kMiddle).echo_us).status, SonarStatus::kTimeout);
  const World near_max = wall_ahead(3.9);
  SensorSuite s3(near_max, quiet_noise(), {}, 3);
  EXPECT_NEAR(range_of(ping(&s3, kMiddle)), 3.9, 2e-3);
}

TEST(SensorSonar, TooCloseReadsTheMinimumRange) {
  World w;
  w.boxes.push_back(Box{0.11 + 0.005 + 0.05, 0.0, 0.1, 0.4, 0.0});  // face 5 mm ahead
  SensorSuite suite(w, quiet_noise(), {}, 4);
  EXPECT_NEAR(range_of(ping(&suite, kMiddle)), 0.02, 1e-3);
}

TEST(SensorSonar, ThirtyDegreeCone) {
  // A wall segment starting 12 deg off the axis is seen by the cone's 15 deg edge ray...
  World in;
  in.walls.push_back(Wall{1.11, std::tan(12 * kDeg), 1.11, 3.0});
  SensorSuite s1(in, quiet_noise(), {}, 5);
  EXPECT_NEAR(range_of(ping(&s1, kMiddle)), 1.0 / std::cos(15 * kDeg), 2e-3);
  // ...one starting 17 deg off is not.
  World out;
  out.walls.push_back(Wall{1.11, std::tan(17 * kDeg), 1.11, 3.0});
  SensorSuite s2(out, quiet_noise(), {}, 5);
  EXPECT_EQ(ping(&s2, kMiddle).echo_us, kNoTarget);
  // A thin post between two rays is still heard when inside the cone.
  World post;
  post.circles.push_back(Circle{0.11 + std::cos(12 * kDeg), std::sin(12 * kDeg), 0.01});
  SensorSuite s3(post, quiet_noise(), {}, 5);
  EXPECT_NEAR(range_of(ping(&s3, kMiddle)), 0.99, 2e-3);
  World post_out;
  post_out.circles.push_back(Circle{0.11 + std::cos(17 * kDeg), std::sin(17 * kDeg), 0.01});
  SensorSuite s4(post_out, quiet_noise(), {}, 5);
  EXPECT_EQ(ping(&s4, kMiddle).echo_us, kNoTarget);
}

TEST(SensorSonar, RangeNoise) {
  const World w = wall_ahead(2.0);
  SensorNoise n = quiet_noise();
  n.sonar_range_noise_m = 0.01;
  SensorSuite suite(w, n, {}, 6);
  double s = 0, s2 = 0;
  const int count = 200;
  for (int i = 0; i < count; ++i) {
    const double r = range_of(ping(&suite, kMiddle, PlantState(), static_cast<uint64_t>(i) * 100000));
    s += r;
    s2 += r * r;
  }
  const double mean = s / count, sd = std::sqrt(s2 / count - mean * mean);
  EXPECT_NEAR(mean, 2.0, 0.003);
  EXPECT_NEAR(sd, 0.01, 0.002);
}

TEST(SensorSonar, SpecularMissAtGrazingIncidence) {
  // Wall through (1.11, 0) at 20 deg to the beam: every ray meets it beyond 50 deg incidence.
  World w;
  const double c = std::cos(20 * kDeg), s = std::sin(20 * kDeg);
  w.walls.push_back(Wall{1.11 - 3 * c, -3 * s, 1.11 + 3 * c, 3 * s});
  SensorNoise n = quiet_noise();
  n.sonar_specular_miss_prob = 1.0;
  SensorSuite smooth(w, n, {}, 7);
  EXPECT_EQ(ping(&smooth, kMiddle).echo_us, kNoTarget);
  EXPECT_EQ(smooth.truth().sonar_specular_misses, 1u);
  n.sonar_specular_miss_prob = 0.0;
  SensorSuite rough(w, n, {}, 7);
  // The -15 deg ray is nearest: 1 m x sin 20 / sin 35.
  EXPECT_NEAR(range_of(ping(&rough, kMiddle)), std::sin(20 * kDeg) / std::sin(35 * kDeg), 2e-3);
  // Head-on surfaces never go specular.
  const World head_on = wall_ahead(1.0);
  n.sonar_specular_miss_prob = 1.0;
  SensorSuite s3(head_on, n, {}, 7);
  EXPECT_NEAR(range_of(ping(&s3, kMiddle)), 1.0, 2e-3);
  // Probability 0.5: about half the pings lost.
  n.sonar_specular_miss_prob = 0.5;
  SensorSuite half(w, n, {}, 8);
  int lost = 0;
  for (int i = 0; i < 400; ++i) {
    if (ping(&half, kMiddle, PlantState(), static_cast<uint64_t>(i) * 100000).echo_us == kNoTarget) ++lost;
  }
  EXPECT_NEAR(lost, 200, 40);
}

TEST(SensorSonar, DropoutWindowGivesNoPulseForThatSonarOnly) {
  const World w = wall_ahead(1.0);
  SensorFaults f;
  f.sonar_dropout.push_back({0.0, 1.0, kMiddle});
  SensorSuite suite(w, quiet_noise(), f, 9);
  const Echo e = ping(&suite, kMiddle);
  ASSERT_TRUE(e.fresh);
  EXPECT_EQ(e.echo_us, 0u);
  EXPECT_EQ(e.at_us, 10000u);  // the HAL's rise timeout
  EXPECT_EQ(sonar_reading(e.echo_us).status, SonarStatus::kNoEcho);
  EXPECT_GT(ping(&suite, kLeft, PlantState(), 100000).echo_us, 0u);
  EXPECT_NEAR(range_of(ping(&suite, kMiddle, PlantState(), 1100000)), 1.0, 2e-3);  // after the window
  SensorFaults all;
  all.sonar_dropout.push_back({0.0, 1.0, -1});
  SensorSuite s2(w, quiet_noise(), all, 9);
  EXPECT_EQ(ping(&s2, kRight).echo_us, 0u);
}

TEST(SensorSonar, CrossTalkFromAPingStillInTheAir) {
  // Three parallel sonars 5 cm apart facing a wall 1 m ahead, fired 1 ms apart.
  const World w = wall_ahead(1.0);
  SensorNoise n = quiet_noise();
  n.sonar_geometry.left = {0.11f, 0.05f, 0.0f};
  n.sonar_geometry.right = {0.11f, -0.05f, 0.0f};
  n.sonar_crosstalk_prob = 1.0;
  for (int with = 0; with < 2; ++with) {
    n.sonar_crosstalk_prob = with ? 1.0 : 0.0;
    SensorSuite suite(w, n, {}, 10);
    SensorInputs in;
    PlantState p;
    suite.sample(0, p, 0, 0, false, 0, &in);
    suite.sample(1000, p, 0, 0, true, kLeft, &in);    // left fired at 0
    suite.sample(2000, p, 0, 0, true, kMiddle, &in);  // middle fired at 1000 us
    uint32_t middle = 0;
    for (uint64_t t = 3000; t < 60000 && middle == 0; t += 1000) {
      suite.sample(t, p, 0, 0, false, 0, &in);
      if (in.echo_fresh[kMiddle]) middle = in.echo_us[kMiddle];
    }
    const double own = 2.0 / 343.0 * 1e6;
    const double stray = (1.0 + std::hypot(1.0, 0.05)) / 343.0 * 1e6 - 1000.0;
    if (with) {
      EXPECT_NEAR(static_cast<double>(middle), stray, 2.0);
      EXPECT_EQ(suite.truth().sonar_crosstalk, 1u);
    } else {
      EXPECT_NEAR(static_cast<double>(middle), own, 1.0);
    }
  }
}
