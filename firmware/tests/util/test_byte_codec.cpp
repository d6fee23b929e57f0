// SPDX-License-Identifier: MIT
#include "rover/util/byte_codec.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

using namespace rover::util;

TEST(ByteCodec, LittleEndianByteOrder) {
  uint8_t b[4] = {};
  put_u16(b, 0x1234);
  EXPECT_EQ(b[0], 0x34);
  EXPECT_EQ(b[1], 0x12);
  put_u32(b, 0xA1B2C3D4u);
  EXPECT_EQ(b[0], 0xD4);
  EXPECT_EQ(b[1], 0xC3);
  EXPECT_EQ(b[2], 0xB2);
  EXPECT_EQ(b[3], 0xA1);
  put_i16(b, -2);
  EXPECT_EQ(b[0], 0xFE);
  EXPECT_EQ(b[1], 0xFF);
}

TEST(ByteCodec, ExtremeIntegersRoundTrip) {
  uint8_t b[4];
  for (uint16_t v : {uint16_t{0}, uint16_t{1}, uint16_t{0x7FFF}, uint16_t{0x8000}, uint16_t{0xFFFF}}) {
    put_u16(b, v);
    EXPECT_EQ(get_u16(b), v);
  }
  for (int16_t v :
       {std::numeric_limits<int16_t>::min(), int16_t{-1}, int16_t{0}, std::numeric_limits<int16_t>::max()}) {
    put_i16(b, v);
    EXPECT_EQ(get_i16(b), v);
  }
  for (uint32_t v : {0u, 1u, 0x7FFFFFFFu, 0x80000000u, 0xFFFFFFFFu}) {
    put_u32(b, v);
    EXPECT_EQ(get_u32(b), v);
  }
  for (int32_t v : {std::numeric_limits<int32_t>::min(), -1, 0, std::numeric_limits<int32_t>::max()}) {
    put_i32(b, v);
    EXPECT_EQ(get_i32(b), v);
  }
  put_u8(b, 0xAB);
  EXPECT_EQ(get_u8(b), 0xAB);
}

TEST(ByteCodec, FloatTravelsAsBinary32BitPattern) {
  uint8_t b[4];
  put_f32(b, 1.0f);  // 0x3F800000
  EXPECT_EQ(b[0], 0x00);
  EXPECT_EQ(b[1], 0x00);
  EXPECT_EQ(b[2], 0x80);
  EXPECT_EQ(b[3], 0x3F);
  for (float v : {0.0f, -0.0f, 1.5e-38f, -3.25f, std::numeric_limits<float>::max(),
                  std::numeric_limits<float>::infinity(), std::numeric_limits<float>::denorm_min()}) {
    put_f32(b, v);
    const float back = get_f32(b);
    uint32_t a_bits, b_bits;
    std::memcpy(&a_bits, &v, 4);
    std::memcpy(&b_bits, &back, 4);
    EXPECT_EQ(a_bits, b_bits) << v;
  }
  put_f32(b, std::numeric_limits<float>::quiet_NaN());
  EXPECT_TRUE(std::isnan(get_f32(b)));
}

TEST(ByteCodec, WriterNeverWritesPastCapacity) {
  uint8_t buf[8];
  std::memset(buf, 0xEE, sizeof buf);
  ByteWriter w(buf, 5);
  w.u16(0x0102);
  w.u16(0x0304);
  EXPECT_TRUE(w.ok());
  w.u32(0xDEADBEEF);  // needs 4, only 1 left
  EXPECT_FALSE(w.ok());
  w.u8(0x99);  // would fit, but the writer has failed: nothing more is written
  EXPECT_FALSE(w.ok());
  EXPECT_EQ(w.size(), 4u);
  EXPECT_EQ(buf[4], 0xEE);
  EXPECT_EQ(buf[5], 0xEE);
  EXPECT_EQ(buf[0], 0x02);
  EXPECT_EQ(buf[3], 0x03);
}

TEST(ByteCodec, WriterAndReaderAgree) {
  uint8_t buf[17];
  ByteWriter w(buf, sizeof buf);
  w.u8(7);
  w.i16(-12345);
  w.u16(54321);
  w.i32(-2000000000);
  w.u32(4000000000u);
  w.f32(-0.125f);
  EXPECT_TRUE(w.ok());
  EXPECT_EQ(w.size(), 17u);
  ByteReader r(buf, w.size());
  EXPECT_EQ(r.u8(), 7);
  EXPECT_EQ(r.i16(), -12345);
  EXPECT_EQ(r.u16(), 54321);
  EXPECT_EQ(r.i32(), -2000000000);
  EXPECT_EQ(r.u32(), 4000000000u);
  EXPECT_EQ(r.f32(), -0.125f);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.remaining(), 0u);
}

TEST(ByteCodec, ReaderPastEndGivesZeroAndFails) {
  const uint8_t buf[3] = {1, 2, 3};
  ByteReader r(buf, sizeof buf);
  EXPECT_EQ(r.u16(), 0x0201);
  EXPECT_EQ(r.u16(), 0);  // only one byte left
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.u8(), 0);  // stays failed
  EXPECT_EQ(r.position(), 2u);
}

TEST(ByteCodec, ZeroCapacityWriterIsSafeWithNullBuffer) {
  ByteWriter w(nullptr, 0);
  w.u8(1);
  EXPECT_FALSE(w.ok());
  EXPECT_EQ(w.size(), 0u);
}
