// SPDX-License-Identifier: MIT
#include "rover/app/board_clock.h"

#include <gtest/gtest.h>

using rover::app::MsClock;
using rover::app::next_deadline;
using rover::app::time_reached;

TEST(BoardClock, DeadlinesWorkAcrossTheMicrosWrap) {
  EXPECT_TRUE(time_reached(1000, 1000));
  EXPECT_TRUE(time_reached(1001, 1000));
  EXPECT_FALSE(time_reached(999, 1000));
  // due 10 us after the wrap, now 10 us before it: not yet; 20 us later: reached.
  EXPECT_FALSE(time_reached(0xFFFFFFF6u, 10u));
  EXPECT_TRUE(time_reached(10u, 0xFFFFFFF6u));
  EXPECT_TRUE(time_reached(10u, 10u));
}

TEST(BoardClock, NextDeadlineKeepsThePeriodAndSkipsMissedOnes) {
  EXPECT_EQ(next_deadline(20500, 20000, 20000), 40000u);  // on time: one period on, no drift
  EXPECT_EQ(next_deadline(95000, 20000, 20000), 115000u);  // 3 periods late: one from now, no burst
  EXPECT_EQ(next_deadline(5u, 0xFFFFFFF0u, 20000), 0xFFFFFFF0u + 20000u);  // wraps like micros()
}

TEST(BoardClock, MillisecondsStayContinuousWhenMicrosWraps) {
  MsClock c;
  EXPECT_FALSE(c.started());
  c.advance(0xFFFFFFFFu - 2500u);  // 4294964.79 ms
  EXPECT_TRUE(c.started());
  const uint32_t start = c.ms();
  EXPECT_EQ(start, 4294964u);
  uint32_t now = 0xFFFFFFFFu - 2500u;
  for (int i = 0; i < 10; ++i) {
    now += 700u;  // crosses 2^32 on the 4th step
    c.advance(now);
  }
  EXPECT_EQ(c.ms(), start + 7u);  // 7000 us later, remainders carried
  c.advance(now + 333u);
  c.advance(now + 666u);
  c.advance(now + 1000u);
  EXPECT_EQ(c.ms(), start + 8u);
}
