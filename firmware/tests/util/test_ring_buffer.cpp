// SPDX-License-Identifier: MIT
#include "rover/util/ring_buffer.h"

#include <gtest/gtest.h>

#include <cstdint>

using rover::util::RingBuffer;

TEST(RingBuffer, StartsEmpty) {
  RingBuffer<int32_t, 4> rb;
  EXPECT_TRUE(rb.empty());
  EXPECT_FALSE(rb.full());
  EXPECT_EQ(rb.size(), 0u);
  EXPECT_EQ(rb.capacity(), 4u);
  EXPECT_EQ(rb.dropped(), 0u);
  int32_t out = 99;
  EXPECT_FALSE(rb.pop(&out));
  EXPECT_EQ(out, 99);  // untouched when empty
}

TEST(RingBuffer, FifoOrder) {
  RingBuffer<int32_t, 4> rb;
  EXPECT_TRUE(rb.push(1));
  EXPECT_TRUE(rb.push(2));
  EXPECT_TRUE(rb.push(3));
  EXPECT_EQ(rb.at(0), 1);
  EXPECT_EQ(rb.newest(), 3);
  int32_t v = 0;
  ASSERT_TRUE(rb.pop(&v));
  EXPECT_EQ(v, 1);
  ASSERT_TRUE(rb.pop(&v));
  EXPECT_EQ(v, 2);
  EXPECT_EQ(rb.size(), 1u);
}

TEST(RingBuffer, FullRefusesAndCountsDrops) {
  RingBuffer<int32_t, 3> rb;
  for (int32_t i = 0; i < 3; ++i) EXPECT_TRUE(rb.push(i));
  EXPECT_TRUE(rb.full());
  EXPECT_FALSE(rb.push(100));
  EXPECT_FALSE(rb.push(101));
  EXPECT_EQ(rb.dropped(), 2u);
  EXPECT_EQ(rb.size(), 3u);
  // The refused items did not overwrite the oldest ones.
  EXPECT_EQ(rb.at(0), 0);
  EXPECT_EQ(rb.newest(), 2);
}

TEST(RingBuffer, WrapsAroundManyTimes) {
  RingBuffer<uint16_t, 5> rb;
  uint16_t next_in = 0, next_out = 0;
  // Push 3, pop 2 per round so head and tail cross the end of the array repeatedly.
  for (int round = 0; round < 100; ++round) {
    for (int k = 0; k < 3 && !rb.full(); ++k) ASSERT_TRUE(rb.push(next_in++));
    for (int k = 0; k < 2; ++k) {
      uint16_t v;
      ASSERT_TRUE(rb.pop(&v));
      ASSERT_EQ(v, next_out++);
    }
    for (uint16_t i = 0; i < rb.size(); ++i) ASSERT_EQ(rb.at(i), static_cast<uint16_t>(next_out + i));
  }
  uint16_t v;
  while (rb.pop(&v)) ASSERT_EQ(v, next_out++);
  EXPECT_EQ(next_out, next_in);
}

TEST(RingBuffer, DropCounterSaturates) {
  RingBuffer<uint8_t, 1> rb;
  ASSERT_TRUE(rb.push(1));
  for (uint32_t i = 0; i < 70000; ++i) rb.push(2);
  EXPECT_EQ(rb.dropped(), UINT16_MAX);
}

TEST(RingBuffer, ClearEmptiesButKeepsDropCount) {
  RingBuffer<int32_t, 2> rb;
  rb.push(1);
  rb.push(2);
  rb.push(3);
  rb.clear();
  EXPECT_TRUE(rb.empty());
  EXPECT_EQ(rb.dropped(), 1u);
  EXPECT_TRUE(rb.push(7));
  int32_t v = 0;
  ASSERT_TRUE(rb.pop(&v));
  EXPECT_EQ(v, 7);
}
