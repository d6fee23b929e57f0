// SPDX-License-Identifier: MIT
#include "rover/link/link_monitor.h"

#include <gtest/gtest.h>

#include <cstdint>

using namespace rover::link;

TEST(LinkMonitor, FirstFrameCountsNoLoss) {
  LinkMonitor m;
  EXPECT_FALSE(m.has_seq());
  EXPECT_EQ(m.record(DecodeStatus::kOk, 17), 0);
  EXPECT_TRUE(m.has_seq());
  EXPECT_EQ(m.last_seq(), 17);
  EXPECT_EQ(m.counters().ok, 1u);
  EXPECT_EQ(m.counters().lost, 0u);
}

TEST(LinkMonitor, ConsecutiveFramesAcrossWrapLoseNothing) {
  LinkMonitor m;
  for (int i = 0; i < 600; ++i) EXPECT_EQ(m.record(DecodeStatus::kOk, static_cast<uint8_t>(250 + i)), 0) << i;
  EXPECT_EQ(m.counters().ok, 600u);
  EXPECT_EQ(m.counters().lost, 0u);
  EXPECT_EQ(m.counters().duplicates, 0u);
}

TEST(LinkMonitor, WrapFrom255To0IsOneStep) {
  LinkMonitor m;
  m.record(DecodeStatus::kOk, 254);
  EXPECT_EQ(m.record(DecodeStatus::kOk, 255), 0);
  EXPECT_EQ(m.record(DecodeStatus::kOk, 0), 0);
  EXPECT_EQ(m.record(DecodeStatus::kOk, 1), 0);
  EXPECT_EQ(m.counters().lost, 0u);
}

TEST(LinkMonitor, CountsGapsIncludingAcrossWrap) {
  LinkMonitor m;
  m.record(DecodeStatus::kOk, 10);
  EXPECT_EQ(m.record(DecodeStatus::kOk, 13), 2);   // 11, 12 lost
  m.record(DecodeStatus::kOk, 253);                // 239 lost
  EXPECT_EQ(m.record(DecodeStatus::kOk, 2), 4);    // 254, 255, 0, 1 lost
  EXPECT_EQ(m.counters().lost, 2u + 239u + 4u);
  EXPECT_EQ(m.counters().ok, 4u);
}

TEST(LinkMonitor, RejectsDoNotMoveTheSequence) {
  // Corrupted frames between two good ones were lost frames too, and are counted as such once the
  // next good frame shows the gap; the reject counter says why.
  LinkMonitor m;
  m.record(DecodeStatus::kOk, 100);
  EXPECT_EQ(m.record(DecodeStatus::kBadCrc, 101), 0);
  EXPECT_EQ(m.record(DecodeStatus::kBadCrc, 0), 0);
  EXPECT_EQ(m.last_seq(), 100);
  EXPECT_EQ(m.record(DecodeStatus::kOk, 102), 1);
  EXPECT_EQ(m.counters().bad_crc, 2u);
  EXPECT_EQ(m.counters().lost, 1u);
}

TEST(LinkMonitor, CountsRejectsByReason) {
  LinkMonitor m;
  m.record(DecodeStatus::kBadLength, 0);
  m.record(DecodeStatus::kBadCrc, 0);
  m.record(DecodeStatus::kBadCrc, 0);
  m.record(DecodeStatus::kBadVersion, 0);
  m.record(DecodeStatus::kBadType, 0);
  m.record(DecodeStatus::kBadType, 0);
  m.record(DecodeStatus::kBadType, 0);
  m.record(DecodeStatus::kBadValue, 0);
  const LinkCounters& c = m.counters();
  EXPECT_EQ(c.bad_length, 1u);
  EXPECT_EQ(c.bad_crc, 2u);
  EXPECT_EQ(c.bad_version, 1u);
  EXPECT_EQ(c.bad_type, 3u);
  EXPECT_EQ(c.bad_value, 1u);
  EXPECT_EQ(c.rejected(), 8u);
  EXPECT_EQ(c.ok, 0u);
  EXPECT_FALSE(m.has_seq());
  EXPECT_EQ(m.count(DecodeStatus::kBadType), 3u);
  EXPECT_EQ(m.count(DecodeStatus::kOk), 0u);
}

TEST(LinkMonitor, DuplicateIsCountedNotLost) {
  LinkMonitor m;
  m.record(DecodeStatus::kOk, 9);
  EXPECT_EQ(m.record(DecodeStatus::kOk, 9), 0);
  EXPECT_EQ(m.counters().duplicates, 1u);
  EXPECT_EQ(m.counters().lost, 0u);
  EXPECT_EQ(m.counters().ok, 2u);
}

TEST(LinkMonitor, ResetForgetsEverything) {
  LinkMonitor m;
  m.record(DecodeStatus::kOk, 1);
  m.record(DecodeStatus::kOk, 5);
  m.record(DecodeStatus::kBadCrc, 0);
  m.reset();
  EXPECT_FALSE(m.has_seq());
  EXPECT_EQ(m.counters().ok, 0u);
  EXPECT_EQ(m.counters().lost, 0u);
  EXPECT_EQ(m.counters().rejected(), 0u);
  EXPECT_EQ(m.record(DecodeStatus::kOk, 200), 0);
}
