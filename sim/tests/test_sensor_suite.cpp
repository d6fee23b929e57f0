// SPDX-License-Identifier: MIT
// The whole suite: determinism, parameter checks, and the real sensor board reading it.
#include "sim/sensors/sensor_suite.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "rover/app/sensor_board.h"
#include "sim/tests/sensor_test_util.h"

using rover::app::SensorInputs;
using rover::sim::Box;
using rover::sim::PlantState;
using rover::sim::SensorFaults;
using rover::sim::SensorNoise;
using rover::sim::SensorSuite;
using rover::sim::TapePath;
using rover::sim::World;
using rover::sim::testing::pose_at;

namespace {
constexpr double kR = 0.034;  // wheel radius (MODEL.md section 2)

World busy_world() {
  World w;
  w.has_gps_origin = true;
  w.boxes.push_back(Box{3.0, 0.3, 0.4, 0.4, 0.2});
  w.circles.push_back({2.0, -1.0, 0.1});
  w.walls.push_back({-1.0, 2.0, 5.0, 2.0});
  w.tapes.push_back(TapePath{{{0.0, 0.0}, {5.0, 0.5}}});
  w.magnetic.push_back({1.5, 0.0, 0.5, 0.4, 1.5});
  return w;
}

SensorNoise noisy() {
  SensorNoise n;
  n.encoder_bounce_prob = 0.05;
  n.sonar_crosstalk_prob = 0.5;
  n.gps_multipath_prob = 0.1;
  n.gps_rate_hz = 5.0;
  n.gps_baud = 38400;
  return n;
}

SensorFaults some_faults() {
  SensorFaults f;
  f.gyro_freeze.push_back({1.0, 1.5});
  f.gps_outage.push_back({2.0, 2.5});
  f.gps_jump.push_back({3.0, 3.5, 5.0, 0.0});
  f.sonar_dropout.push_back({0.5, 1.0, 2});
  return f;
}

// Serialise everything one sample produced.
void append(const SensorInputs& in, std::string* out) {
  auto put = [out](const void* p, size_t n) { out->append(static_cast<const char*>(p), n); };
  put(in.edges_left_us, sizeof(uint32_t) * in.edges_left_count);
  put(in.edges_right_us, sizeof(uint32_t) * in.edges_right_count);
  put(&in.gyro_z_raw, sizeof in.gyro_z_raw);
  put(&in.gyro_fresh, 1);
  put(&in.mag_x_raw, 2);
  put(&in.mag_y_raw, 2);
  put(&in.mag_z_raw, 2);
  put(&in.compass_fresh, 1);
  put(in.echo_us, sizeof in.echo_us);
  put(in.echo_fresh, sizeof in.echo_fresh);
  put(&in.ir_left_high, 1);
  put(&in.ir_middle_high, 1);
  put(&in.ir_right_high, 1);
  if (in.gps_size) put(in.gps_bytes, in.gps_size);
}

// 4 s of a curving drive at 1 kHz, sonars fired in turn every 40 ms.
std::string drive(const World& w, const SensorNoise& n, const SensorFaults& f, uint64_t seed) {
  SensorSuite suite(w, n, f, seed);
  SensorInputs in;
  std::string bytes;
  for (uint64_t k = 0; k <= 4000; ++k) {
    const double t = static_cast<double>(k) * 1e-3;
    const PlantState p = pose_at(t, 0.6, 0.3, 0.0, 0.0, 0.0);
    const bool fire = k % 40 == 0;
    suite.sample(k * 1000, p, 17.0, 18.5, fire, static_cast<int>((k / 40) % 3), &in);
    append(in, &bytes);
  }
  return bytes;
}
}  // namespace

TEST(SensorSuite, SameSeedSameBytesOtherSeedOtherBytes) {
  const World w = busy_world();
  const std::string a = drive(w, noisy(), some_faults(), 123);
  const std::string b = drive(w, noisy(), some_faults(), 123);
  const std::string c = drive(w, noisy(), some_faults(), 124);
  EXPECT_GT(a.size(), 10000u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(SensorSuite, RejectsBadParameters) {
  const World w;
  SensorNoise n;
  n.gps_rate_hz = 0.5;
  EXPECT_THROW(SensorSuite(w, n, {}, 1), std::invalid_argument);
  n = SensorNoise();
  n.encoder_duty = 1.0;
  EXPECT_THROW(SensorSuite(w, n, {}, 1), std::invalid_argument);
  n = SensorNoise();
  n.sonar_rays = 0;
  EXPECT_THROW(SensorSuite(w, n, {}, 1), std::invalid_argument);
  n = SensorNoise();
  n.encoder_bounce_max_us = 1500.0;  // would not be debounced: not a bounce
  EXPECT_THROW(SensorSuite(w, n, {}, 1), std::invalid_argument);
  SensorSuite ok(w, SensorNoise(), {}, 1);
  SensorInputs in;
  ok.sample(1000, PlantState(), 0, 0, false, 0, &in);
  EXPECT_THROW(ok.sample(500, PlantState(), 0, 0, false, 0, &in), std::invalid_argument);
}

TEST(SensorSuite, ClearsTheInputsEachCall) {
  const World w;
  SensorSuite suite(w, SensorNoise(), {}, 1);
  SensorInputs in;
  suite.sample(0, PlantState(), 0, 0, false, 0, &in);
  EXPECT_TRUE(in.gyro_fresh);
  suite.sample(1000, PlantState(), 0, 0, false, 0, &in);
  EXPECT_FALSE(in.gyro_fresh);  // 100 Hz: nothing new 1 ms later
  EXPECT_EQ(in.gps_size, 0u);
  EXPECT_EQ(in.gps_bytes, nullptr);
}

TEST(SensorSuite, TheSensorBoardReadsTheSyntheticSensors) {
  // Straight East at 0.5 m/s on a tape, a box 2.5 m ahead, outdoors: the real board's readings.
  World w;
  w.has_gps_origin = true;
  w.tapes.push_back(TapePath{{{-1.0, 0.0}, {10.0, 0.0}}});
  w.boxes.push_back(Box{3.5, 0.0, 0.5, 1.0, 0.0});
  const SensorNoise n;  // defaults
  SensorSuite suite(w, n, {}, 99);
  rover::app::SensorBoard board;
  SensorInputs in;
  in.direction_left = in.direction_right = 1;  // no motor board here: the HAL's override
  const double v = 0.5;
  bool fire = false;
  int which = 0;
  float middle_range = -1.0f;
  for (uint64_t k = 0; k <= 2000; ++k) {
    const double t = static_cast<double>(k) * 1e-3;
    const PlantState p = pose_at(t, v, 0.0);
    suite.sample(k * 1000, p, v / kR, v / kR, fire, which, &in);
    const auto& out = board.tick(static_cast<uint32_t>(k * 1000), in);
    fire = out.fire_sonar;
    which = static_cast<int>(out.sonar_to_fire);
    const auto mid = board.sonar(rover::sensing::SonarId::kMiddle);
    if (mid.valid()) middle_range = mid.range_m;
  }
  const double x_end = v * 2.0;
  EXPECT_NEAR(static_cast<double>(board.encoder_left().speed_m_s()), v, 0.02);
  EXPECT_NEAR(static_cast<double>(board.encoder_right().speed_m_s()), v, 0.02);
  EXPECT_NEAR(static_cast<double>(board.encoder_left().distance_m()), x_end, 0.02);
  EXPECT_NEAR(static_cast<double>(board.heading().yaw_rad()), 0.0, 0.05);
  EXPECT_NEAR(static_cast<double>(middle_range), 3.25 - 0.11 - x_end, 0.03);  // face - sonar
  EXPECT_EQ(board.line().state().code(), 0b010);
  EXPECT_TRUE(board.gps().fix().valid);
  EXPECT_EQ(board.gps().counters().accepted, 4u);  // epochs at 0 and 1 s
  EXPECT_EQ(board.gps().rejected(), 0u);
}
