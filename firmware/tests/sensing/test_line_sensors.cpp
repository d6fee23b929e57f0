// SPDX-License-Identifier: MIT
#include "rover/sensing/line_sensors.h"

#include <gtest/gtest.h>

#include <cstdint>

using rover::sensing::line_code;
using rover::sensing::LineSensors;
using rover::sensing::LineSensorsParams;
using rover::sensing::LineState;

TEST(LineSensors, ActiveLowLevelMeansLineSeen) {
  LineSensors s;
  // LOW (false) = black line under the sensor.
  LineState st = s.update(true, false, true);
  EXPECT_FALSE(st.left);
  EXPECT_TRUE(st.middle);
  EXPECT_FALSE(st.right);
  EXPECT_EQ(st.code(), 0b010);
  EXPECT_EQ(s.update(false, false, false).code(), 0b111);
  EXPECT_EQ(s.update(true, true, true).code(), 0b000);
  EXPECT_EQ(s.update(false, true, true).code(), 0b100);
  EXPECT_EQ(s.update(true, true, false).code(), 0b001);
}

TEST(LineSensors, ActiveHighOption) {
  LineSensorsParams p;
  p.active_low = false;
  LineSensors s(p);
  EXPECT_EQ(s.update(true, false, false).code(), 0b100);
  EXPECT_EQ(s.raw_state().code(), 0b100);
}

TEST(LineSensors, CodePackingRoundTrips) {
  for (uint8_t c = 0; c < 8; ++c) {
    const LineState s = LineState::from_code(c);
    EXPECT_EQ(s.code(), c);
    EXPECT_EQ(line_code(s.left, s.middle, s.right), c);
  }
  EXPECT_EQ(line_code(true, false, false), 4);
  EXPECT_EQ(line_code(false, true, false), 2);
  EXPECT_EQ(line_code(false, false, true), 1);
  EXPECT_EQ(LineState::from_code(0xF9).code(), 1);  // high bits ignored
  EXPECT_TRUE(LineState::from_code(0).none());
  EXPECT_FALSE(LineState::from_code(2).none());
  EXPECT_TRUE(LineState::from_code(5) == LineState::from_code(5));
  EXPECT_TRUE(LineState::from_code(5) != LineState::from_code(4));
}

TEST(LineSensors, NoFilterByDefaultPassesEverySample) {
  LineSensors s;
  EXPECT_EQ(s.params().filter_samples, 1);
  EXPECT_TRUE(s.update(true, false, true).middle);
  EXPECT_FALSE(s.update(true, true, true).middle);
  EXPECT_TRUE(s.update(true, false, true).middle);
}

TEST(LineSensors, MajorityOfThreeRemovesASingleFlicker) {
  LineSensorsParams p;
  p.filter_samples = 3;
  LineSensors s(p);
  // Middle sees the line steadily; one sample drops out.
  EXPECT_TRUE(s.update(true, false, true).middle);
  EXPECT_TRUE(s.update(true, false, true).middle);
  EXPECT_TRUE(s.update(true, true, true).middle);  // flicker filtered
  EXPECT_TRUE(s.update(true, false, true).middle);
  EXPECT_TRUE(s.update(true, false, true).middle);
  // A real change passes after two samples.
  EXPECT_TRUE(s.update(true, true, true).middle);
  EXPECT_FALSE(s.update(true, true, true).middle);
  EXPECT_EQ(s.raw_state().code(), 0);
  // Left flickers on once: filtered.
  EXPECT_FALSE(s.update(false, true, true).left);
  EXPECT_FALSE(s.update(true, true, true).left);
}

TEST(LineSensors, FirstSampleIsNotBiasedToNoLine) {
  LineSensorsParams p;
  p.filter_samples = 5;
  LineSensors s(p);
  EXPECT_EQ(s.update(true, false, true).code(), 0b010);
}

TEST(LineSensors, EvenLengthTieKeepsPrevious) {
  LineSensorsParams p;
  p.filter_samples = 2;
  LineSensors s(p);
  EXPECT_TRUE(s.update(true, false, true).middle);
  EXPECT_TRUE(s.update(true, true, true).middle);    // 1 of 2: tie, keep seen
  EXPECT_FALSE(s.update(true, true, true).middle);   // 0 of 2
  EXPECT_FALSE(s.update(true, false, true).middle);  // tie, keep not seen
  EXPECT_TRUE(s.update(true, false, true).middle);
}

TEST(LineSensors, FilterLengthIsClamped) {
  LineSensorsParams p;
  p.filter_samples = 0;
  LineSensors zero(p);
  EXPECT_TRUE(zero.update(true, false, true).middle);
  EXPECT_FALSE(zero.update(true, true, true).middle);
  p.filter_samples = 200;  // clamped to 8
  LineSensors big(p);
  for (int i = 0; i < 8; ++i) big.update(true, false, true);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(big.update(true, true, true).middle) << i;  // 4 of 8: tie
  EXPECT_FALSE(big.update(true, true, true).middle);
}

TEST(LineSensors, ResetForgetsHistory) {
  LineSensorsParams p;
  p.filter_samples = 3;
  LineSensors s(p);
  s.update(false, false, false);
  s.update(false, false, false);
  s.reset();
  EXPECT_EQ(s.state().code(), 0);
  EXPECT_EQ(s.update(true, true, true).code(), 0);
}
