// SPDX-License-Identifier: MIT
// EchoTimer: HC-SR04 echo pulse widths from edge timestamps, no pulse, over-long pulse.
#include <gtest/gtest.h>

#include "hal_avr/echo_timer.h"

using rover::hal::EchoTimer;

TEST(EchoTimer, MeasuresThePulseBetweenItsEdges) {
  EchoTimer e;
  uint32_t echo = 1;
  EXPECT_FALSE(e.poll(0, &echo)) << "not armed";
  e.arm(1000);
  EXPECT_TRUE(e.armed());
  e.on_edge(false, 1100);  // a falling edge before any rise is noise
  e.on_edge(true, 1450);
  EXPECT_FALSE(e.poll(2000, &echo));
  e.on_edge(false, 1450 + 5831);  // 1.0 m at 343 m/s
  ASSERT_TRUE(e.poll(9000, &echo));
  EXPECT_EQ(echo, 5831u);
  EXPECT_FALSE(e.armed());
  EXPECT_FALSE(e.poll(9001, &echo)) << "one result per measurement";
  e.on_edge(true, 9500);
  EXPECT_FALSE(e.poll(10000, &echo)) << "edges while not armed are ignored";
}

TEST(EchoTimer, NoRisingEdgeMeansNoPulse) {
  EchoTimer e;
  uint32_t echo = 1;
  e.arm(0xFFFFF000u);  // across the micros() wrap
  EXPECT_FALSE(e.poll(0xFFFFF000u + 9999u, &echo));
  ASSERT_TRUE(e.poll(0xFFFFF000u + 10000u, &echo));
  EXPECT_EQ(echo, 0u);
}

TEST(EchoTimer, ReportsAnOverlongPulseWithoutWaitingForItsEnd) {
  EchoTimer e;
  uint32_t echo = 0;
  e.arm(0);
  e.on_edge(true, 500);
  EXPECT_FALSE(e.poll(30499, &echo));
  ASSERT_TRUE(e.poll(30600, &echo));
  EXPECT_EQ(echo, 30100u);
  EXPECT_GE(echo, 23300u) << "above sensing::SonarParams::timeout_us: reads as kTimeout";
}

TEST(EchoTimer, ArmingAgainDropsTheMeasurementInProgress) {
  EchoTimer e;
  uint32_t echo = 0;
  e.arm(0);
  e.on_edge(true, 400);
  e.arm(40000);
  e.on_edge(false, 40100);  // the old pulse's end
  e.on_edge(true, 40500);
  e.on_edge(false, 41500);
  ASSERT_TRUE(e.poll(42000, &echo));
  EXPECT_EQ(echo, 1000u);
}

TEST(EchoTimer, AnEdgeNewerThanTheLoopClockIsNotATimeout) {
  // The loop reads micros(), then the interrupt stamps the rising edge a little later; a poll
  // with the loop's (older) time must not see a huge elapsed time.
  EchoTimer e;
  uint32_t echo = 0;
  e.arm(1000);
  e.on_edge(true, 1600);
  EXPECT_FALSE(e.poll(1590, &echo));
  e.on_edge(false, 1600 + 2000);
  ASSERT_TRUE(e.poll(3000, &echo));
  EXPECT_EQ(echo, 2000u);
}
