// SPDX-License-Identifier: MIT
#include "rover/util/quantize.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

using namespace rover::util;

TEST(Quantize, RoundsHalfAwayFromZero) {
  EXPECT_EQ(round_to_i32(0.5f), 1);
  EXPECT_EQ(round_to_i32(-0.5f), -1);
  EXPECT_EQ(round_to_i32(1.49f), 1);
  EXPECT_EQ(round_to_i32(-1.49f), -1);
  EXPECT_EQ(round_to_i32(2.5f), 3);
  EXPECT_EQ(round_to_i32(-2.5f), -3);
  EXPECT_EQ(round_to_i32(0.0f), 0);
  EXPECT_EQ(round_to_i32(-0.0f), 0);
}

TEST(Quantize, RoundsExactlyNearHalves) {
  // The largest float below 0.5: adding 0.5 in float would round the sum up to 1.
  EXPECT_EQ(round_to_i32(std::nextafter(0.5f, 0.0f)), 0);
  EXPECT_EQ(round_to_i32(-std::nextafter(0.5f, 0.0f)), 0);
  EXPECT_EQ(round_to_i32(8388609.0f), 8388609);  // 2^23 + 1: no fraction left to round
}

TEST(Quantize, SaturatesAtTheInt32Limits) {
  // 2^31 - 128 is the largest float below 2^31: still in range; 2^31 itself saturates.
  EXPECT_EQ(round_to_i32(2147483520.0f), 2147483520);
  EXPECT_EQ(round_to_i32(2147483648.0f), INT32_MAX);
  EXPECT_EQ(round_to_i32(-2147483520.0f), -2147483520);
  EXPECT_EQ(round_to_i32(-2147483648.0f), INT32_MIN);
  EXPECT_EQ(round_to_i32(-std::numeric_limits<float>::quiet_NaN()), 0);
}

TEST(Quantize, SaturatesInsteadOfOverflowing) {
  const float inf = std::numeric_limits<float>::infinity();
  EXPECT_EQ(round_to_i32(3e9f), INT32_MAX);
  EXPECT_EQ(round_to_i32(-3e9f), INT32_MIN);
  EXPECT_EQ(round_to_i32(inf), INT32_MAX);
  EXPECT_EQ(round_to_i32(-inf), INT32_MIN);
  EXPECT_EQ(quantize_i16(40.0f, 1000.0f), INT16_MAX);
  EXPECT_EQ(quantize_i16(-40.0f, 1000.0f), INT16_MIN);
  EXPECT_EQ(quantize_u16(-1.0f, 1000.0f), 0);
  EXPECT_EQ(quantize_u16(70.0f, 1000.0f), UINT16_MAX);
  EXPECT_EQ(quantize_u8(300.0f, 1.0f), 255);
  EXPECT_EQ(quantize_u8(-3.0f, 1.0f), 0);
}

TEST(Quantize, NanIsZeroClampedIntoRange) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(round_to_i32(nan), 0);
  EXPECT_EQ(quantize_i16(nan, 1000.0f), 0);
  EXPECT_EQ(quantize(nan, 1.0f, 5, 10), 5);
}

TEST(Quantize, ScalesToTheResolution) {
  EXPECT_EQ(quantize_i16(1.2345f, 1000.0f), 1235);
  EXPECT_EQ(quantize_i16(-1.2345f, 1000.0f), -1235);
  EXPECT_EQ(quantize_u16(3.9996f, 1000.0f), 4000);
  EXPECT_EQ(quantize(0.26f, 10.0f, 0, 254), 3);
  // Every representable mm value survives int -> float -> int.
  for (int32_t raw = -32768; raw <= 32767; raw += 7) {
    EXPECT_EQ(quantize_i16(static_cast<float>(raw) * 0.001f, 1000.0f), raw);
  }
}
