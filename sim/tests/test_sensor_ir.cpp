// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <cmath>

#include "rover/sensing/line_sensors.h"
#include "sim/sensors/sensor_suite.h"
#include "sim/tests/sensor_test_util.h"

using rover::app::SensorInputs;
using rover::sensing::LineSensors;
using rover::sim::PlantState;
using rover::sim::SensorNoise;
using rover::sim::SensorSuite;
using rover::sim::TapePath;
using rover::sim::World;
using rover::sim::testing::quiet_noise;

namespace {
constexpr double kPi = 3.14159265358979323846;

// A 5 cm tape along the x axis from -5 to 5 m.
World straight_tape() {
  World w;
  w.tape_width_m = 0.05;
  w.tapes.push_back(TapePath{{{-5.0, 0.0}, {5.0, 0.0}}});
  return w;
}

// L<<2 | M<<1 | R as the firmware decodes the pins of one sample at a pose.
uint8_t code_at(SensorSuite* suite, double x, double y, double yaw, uint64_t t_us = 0) {
  PlantState s;
  s.x_m = x;
  s.y_m = y;
  s.yaw_rad = yaw;
  SensorInputs in;
  suite->sample(t_us, s, 0, 0, false, 0, &in);
  LineSensors line;
  return line.update(in.ir_left_high, in.ir_middle_high, in.ir_right_high).code();
}
}  // namespace

TEST(SensorIr, CentredRobotSeesOnlyTheMiddleAndPinsAreActiveLow) {
  const World w = straight_tape();
  SensorSuite suite(w, quiet_noise(), {}, 1);
  PlantState s;
  SensorInputs in;
  suite.sample(0, s, 0, 0, false, 0, &in);
  EXPECT_TRUE(in.ir_left_high);
  EXPECT_FALSE(in.ir_middle_high);  // LOW = black tape under it
  EXPECT_TRUE(in.ir_right_high);
  EXPECT_EQ(code_at(&suite, 0, 0, 0, 1000), 0b010);
}

TEST(SensorIr, LateralOffsetsMoveTheLineAcrossTheBar) {
  const World w = straight_tape();
  SensorSuite suite(w, quiet_noise(), {}, 2);
  // Robot 3 cm right of the line (line on its left): the left sensor (at +0.03 m) is over it.
  EXPECT_EQ(code_at(&suite, 0, -0.03, 0, 0), 0b100);
  EXPECT_EQ(code_at(&suite, 0, 0.03, 0, 1000), 0b001);
  // Half way: both middle and a side see tape (the line is 5 cm, the spacing 3 cm).
  EXPECT_EQ(code_at(&suite, 0, -0.015, 0, 2000), 0b110);
  EXPECT_EQ(code_at(&suite, 0, 0.2, 0, 3000), 0b000);
  // Heading back along the line (yaw = pi) mirrors left and right.
  EXPECT_EQ(code_at(&suite, 0, -0.03, kPi, 4000), 0b001);
}

TEST(SensorIr, BarSitsElevenCentimetresAheadOfTheCentre) {
  const World w = straight_tape();
  SensorSuite suite(w, quiet_noise(), {}, 3);
  // Heading North across the tape: the bar crosses it when the centre is 0.11 m short of it.
  EXPECT_EQ(code_at(&suite, 1.0, -0.11, kPi / 2, 0), 0b111);
  EXPECT_EQ(code_at(&suite, 1.0, -0.11 - 0.035, kPi / 2, 1000), 0b000);
  EXPECT_EQ(code_at(&suite, 1.0, 0.0, kPi / 2, 2000), 0b000);  // the centre over the tape: bar past it
}

TEST(SensorIr, ThresholdOnTheBlackFractionOfTheSpot) {
  const World w = straight_tape();
  SensorNoise n = quiet_noise();
  n.ir_footprint_radius_m = 0.004;
  // Middle spot centred 1 mm inside the tape edge: black fraction ~ 0.66.
  const double y = -(0.025 - 0.001);
  n.ir_threshold = 0.6;
  SensorSuite a(w, n, {}, 4);
  EXPECT_EQ(code_at(&a, 0, y, 0) & 0b010, 0b010);
  n.ir_threshold = 0.7;
  SensorSuite b(w, n, {}, 4);
  EXPECT_EQ(code_at(&b, 0, y, 0) & 0b010, 0);
  // Exactly on the edge half the spot is black: not "more than half".
  n.ir_threshold = 0.5;
  SensorSuite c(w, n, {}, 4);
  EXPECT_EQ(code_at(&c, 0, -0.0251, 0) & 0b010, 0);
  EXPECT_EQ(code_at(&c, 0, -0.0249, 0, 1000) & 0b010, 0b010);
}

TEST(SensorIr, NoTapeMeansAllHigh) {
  World w;
  SensorSuite suite(w, SensorNoise(), {}, 5);
  for (uint64_t t = 0; t < 1000000; t += 1000) ASSERT_EQ(code_at(&suite, 0, 0, 0, t), 0);
}

TEST(SensorIr, AmbientDriftIsBoundedAndFlipsOnlyEdgeReadings) {
  const World w = straight_tape();
  SensorNoise n = quiet_noise();
  n.ir_ambient_walk_per_sqrt_s = 0.3;
  n.ir_ambient_max = 0.2;
  SensorSuite suite(w, n, {}, 6);
  int middle_on_edge_low = 0, samples = 0;
  double lo = 1, hi = -1;
  for (uint64_t t = 0; t < 20000000; t += 1000) {
    // Spot centred on the tape edge (black fraction 0.5): the ambient offset decides.
    const uint8_t edge = code_at(&suite, 0, -0.025, 0, t);
    middle_on_edge_low += (edge & 0b010) ? 1 : 0;
    ++samples;
    for (double a : suite.truth().ir_ambient) {
      lo = std::min(lo, a);
      hi = std::max(hi, a);
    }
  }
  EXPECT_GE(lo, -0.2);
  EXPECT_LE(hi, 0.2);
  EXPECT_LT(lo, -0.1);
  EXPECT_GT(hi, 0.1);
  EXPECT_GT(middle_on_edge_low, samples / 10);
  EXPECT_LT(middle_on_edge_low, samples * 9 / 10);
  // Far from the edges a 0.2 offset never changes a reading.
  SensorSuite s2(w, n, {}, 6);
  for (uint64_t t = 0; t < 5000000; t += 1000) ASSERT_EQ(code_at(&s2, 0, 0, 0, t), 0b010);
}
