// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "rover/sensing/encoder_speed.h"
#include "sim/sensors/sensor_suite.h"
#include "sim/tests/sensor_test_util.h"

using rover::app::SensorInputs;
using rover::sim::SensorNoise;
using rover::sim::SensorSuite;
using rover::sim::World;
using rover::sim::testing::quiet_noise;

namespace {
constexpr double kPi = 3.14159265358979323846;

struct EdgeLog {
  std::vector<uint32_t> left, right;
};

// Constant wheel speeds for duration_s, sampled every step_us.
EdgeLog spin(SensorSuite* suite, double omega_l, double omega_r, double duration_s, uint64_t step_us = 1000,
         uint64_t t0_us = 0, rover::sensing::EncoderSpeed* enc_left = nullptr) {
  EdgeLog run;
  SensorInputs in;
  rover::sim::PlantState st;
  const uint64_t steps = static_cast<uint64_t>(std::llround(duration_s * 1e6 / static_cast<double>(step_us)));
  for (uint64_t k = 0; k <= steps; ++k) {
    const uint64_t t = t0_us + k * step_us;
    suite->sample(t, st, omega_l, omega_r, false, 0, &in);
    EXPECT_LE(in.edges_left_count, SensorInputs::kMaxEdges);
    for (int i = 0; i < in.edges_left_count; ++i) {
      run.left.push_back(in.edges_left_us[i]);
      if (enc_left) enc_left->add_edge(in.edges_left_us[i]);
    }
    for (int i = 0; i < in.edges_right_count; ++i) run.right.push_back(in.edges_right_us[i]);
    if (enc_left) enc_left->update(static_cast<uint32_t>(t));
  }
  return run;
}
}  // namespace

TEST(SensorEncoder, FortyEdgesPerRevolution) {
  World world;
  SensorSuite suite(world, quiet_noise(), {}, 1);
  const double omega = 10.0, T = 2.0;
  const EdgeLog run = spin(&suite, omega, 2.0 * omega, T);
  const double revs = omega * T / (2 * kPi);
  EXPECT_NEAR(static_cast<double>(run.left.size()), 40.0 * revs, 1.0);
  EXPECT_NEAR(static_cast<double>(run.right.size()), 80.0 * revs, 1.0);
  // The integrated angle is omega T plus the random initial phase (within one slot).
  const double pitch = 2 * kPi / 20;
  EXPECT_GE(suite.truth().wheel_angle_left_rad - omega * T, -1e-9);
  EXPECT_LT(suite.truth().wheel_angle_left_rad - omega * T, pitch);
  EXPECT_GE(suite.truth().wheel_angle_right_rad - 2 * omega * T, -1e-9);
  EXPECT_LT(suite.truth().wheel_angle_right_rad - 2 * omega * T, pitch);
}

TEST(SensorEncoder, SymmetricDiscGivesEvenIntervalsAndDutyAlternates) {
  World world;
  SensorSuite suite(world, quiet_noise(), {}, 2);
  const double omega = 10.0;
  const EdgeLog run = spin(&suite, omega, omega, 1.0);
  const double half_period_us = (2 * kPi / 20) / 2 / omega * 1e6;
  ASSERT_GT(run.left.size(), 10u);
  for (size_t i = 1; i < run.left.size(); ++i) {
    EXPECT_NEAR(static_cast<double>(run.left[i] - run.left[i - 1]), half_period_us, 1.5);
  }
  SensorNoise n = quiet_noise();
  n.encoder_duty = 0.4;
  SensorSuite asym(world, n, {}, 2);
  const EdgeLog r2 = spin(&asym, omega, omega, 1.0);
  const double slot_us = (2 * kPi / 20) / omega * 1e6;
  for (size_t i = 2; i < r2.left.size(); ++i) {
    const double a = static_cast<double>(r2.left[i - 1] - r2.left[i - 2]);
    const double b = static_cast<double>(r2.left[i] - r2.left[i - 1]);
    EXPECT_NEAR(a + b, slot_us, 2.0);
    EXPECT_NEAR(std::fabs(a - b), 0.2 * slot_us, 2.0);
  }
}

TEST(SensorEncoder, ReverseRotationStillGivesEdges) {
  World world;
  SensorSuite suite(world, quiet_noise(), {}, 3);
  const EdgeLog run = spin(&suite, -10.0, 0.0, 1.0);
  EXPECT_NEAR(static_cast<double>(run.left.size()), 40.0 * 10.0 / (2 * kPi), 1.0);
  EXPECT_TRUE(run.right.empty());
}

TEST(SensorEncoder, FirmwareRecoversSpeedAndDistance) {
  World world;
  SensorNoise n;  // defaults: jitter and 4 us micros() resolution
  SensorSuite suite(world, n, {}, 4);
  rover::sensing::EncoderSpeed enc;
  enc.set_direction(1);
  const double omega = 15.0, T = 3.0;
  spin(&suite, omega, 0.0, T, 1000, 0, &enc);  // right still: every bounce is on the left
  const double r = 0.034;
  EXPECT_NEAR(static_cast<double>(enc.speed_m_s()), r * omega, 0.01 * r * omega);
  EXPECT_NEAR(static_cast<double>(enc.distance_m()), r * omega * T, static_cast<double>(enc.distance_per_edge()) * 1.5);
  // Default bounce edges (2 %) are all rejected by the 1 ms debounce, none of the real ones.
  EXPECT_GT(suite.truth().bounce_edges, 0u);
  EXPECT_EQ(enc.rejected_edges(), suite.truth().bounce_edges);
}

TEST(SensorEncoder, JitterSpreadsIntervals) {
  World world;
  SensorNoise n = quiet_noise();
  n.encoder_jitter_us = 30.0;
  SensorSuite suite(world, n, {}, 5);
  const EdgeLog run = spin(&suite, 8.0, 8.0, 10.0);
  double sum = 0, sum2 = 0;
  const size_t m = run.left.size() - 1;
  for (size_t i = 1; i < run.left.size(); ++i) {
    const double d = static_cast<double>(run.left[i] - run.left[i - 1]);
    sum += d;
    sum2 += d * d;
  }
  const double mean = sum / static_cast<double>(m);
  const double sd = std::sqrt(sum2 / static_cast<double>(m) - mean * mean);
  EXPECT_NEAR(mean, (2 * kPi / 40) / 8.0 * 1e6, 2.0);
  EXPECT_NEAR(sd, std::sqrt(2.0) * 30.0, 8.0);
}

TEST(SensorEncoder, BounceEdgesComeWithinOneMsAndTheFirmwareRejectsThem) {
  World world;
  SensorNoise n = quiet_noise();
  n.encoder_bounce_prob = 1.0;
  n.encoder_bounce_max_us = 800.0;
  SensorSuite suite(world, n, {}, 6);
  rover::sensing::EncoderSpeed enc;
  const EdgeLog run = spin(&suite, 10.0, 0.0, 2.0, 1000, 0, &enc);
  const uint64_t bounces = suite.truth().bounce_edges;
  ASSERT_GT(bounces, 100u);
  EXPECT_EQ(run.left.size(), suite.truth().edges_generated + bounces);
  for (size_t i = 1; i < run.left.size(); i += 2) {
    const uint32_t gap = run.left[i] - run.left[i - 1];
    EXPECT_GT(gap, 0u);
    EXPECT_LT(gap, 1000u);
  }
  EXPECT_EQ(enc.rejected_edges(), bounces);
  EXPECT_EQ(enc.accepted_edges(), suite.truth().edges_generated);
}

TEST(SensorEncoder, MoreThanMaxEdgesPerTickAreDeferredNotLost) {
  World world;
  SensorSuite suite(world, quiet_noise(), {}, 7);
  // 40 rad/s sampled every 100 ms: ~25 edges per call, more than kMaxEdges.
  EdgeLog run = spin(&suite, 40.0, 40.0, 1.0, 100000);
  const EdgeLog tail = spin(&suite, 0.0, 0.0, 1.0, 100000, 1100000);
  run.left.insert(run.left.end(), tail.left.begin(), tail.left.end());
  run.right.insert(run.right.end(), tail.right.begin(), tail.right.end());
  EXPECT_GT(suite.truth().edges_deferred, 0u);
  EXPECT_EQ(run.left.size() + run.right.size(), suite.truth().edges_generated);
  for (size_t i = 1; i < run.left.size(); ++i) EXPECT_GE(run.left[i], run.left[i - 1]);
}

TEST(SensorEncoder, TimestampsAreMicrosAndWrapAt32Bits) {
  World world;
  SensorSuite suite(world, quiet_noise(), {}, 8);
  rover::sensing::EncoderSpeed enc;
  const uint64_t t0 = (1ull << 32) - 200000;
  const EdgeLog run = spin(&suite, 10.0, 10.0, 0.6, 1000, t0, &enc);
  ASSERT_GT(run.left.size(), 20u);
  EXPECT_GT(run.left.front(), 4000000000u);
  EXPECT_LT(run.left.back(), 1000000u);
  EXPECT_EQ(enc.rejected_edges(), 0u);
  EXPECT_NEAR(static_cast<double>(enc.speed_m_s()), 0.34, 0.01);
}
