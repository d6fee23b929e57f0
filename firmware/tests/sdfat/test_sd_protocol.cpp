// SPDX-License-Identifier: MIT
// CRC7 command frames and CRC16 data checksums of the SD SPI protocol against published values.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "sd_protocol.h"

using rover::sd::sd_command_frame;
using rover::sd::sd_crc16;
using rover::sd::sd_crc7;

namespace {

uint8_t last_byte(uint8_t cmd, uint32_t arg) {
  uint8_t frame[rover::sd::kCommandFrameSize];
  sd_command_frame(cmd, arg, frame);
  return frame[5];
}

// Bit-by-bit reference of CRC-CCITT (0x1021, initial 0).
uint16_t crc16_reference(const std::vector<uint8_t>& data) {
  uint16_t crc = 0;
  for (const uint8_t b : data) {
    crc = static_cast<uint16_t>(crc ^ (b << 8));
    for (int i = 0; i < 8; ++i) {
      crc = static_cast<uint16_t>((crc & 0x8000u) != 0 ? (crc << 1) ^ 0x1021u : crc << 1);
    }
  }
  return crc;
}

}  // namespace

TEST(SdProtocol, CommandFramesCarryKnownCrc7) {
  // The values every SD SPI driver hard-codes or logs (CMD0 0x95 and CMD8 0x87 are in the spec).
  EXPECT_EQ(last_byte(0, 0), 0x95);
  EXPECT_EQ(last_byte(8, 0x1AA), 0x87);
  EXPECT_EQ(last_byte(55, 0), 0x65);
  EXPECT_EQ(last_byte(41, 0x40000000u), 0x77);
  EXPECT_EQ(last_byte(58, 0), 0xFD);
  EXPECT_EQ(last_byte(17, 0), 0x55);
  EXPECT_EQ(last_byte(59, 1), 0x83);
  EXPECT_EQ(last_byte(16, 512), 0x15);
}

TEST(SdProtocol, CommandFrameLayout) {
  uint8_t frame[rover::sd::kCommandFrameSize];
  sd_command_frame(24, 0x12345678u, frame);
  EXPECT_EQ(frame[0], 0x40 | 24);
  EXPECT_EQ(frame[1], 0x12);
  EXPECT_EQ(frame[2], 0x34);
  EXPECT_EQ(frame[3], 0x56);
  EXPECT_EQ(frame[4], 0x78);
  EXPECT_EQ(frame[5] & 1, 1);  // end bit
  EXPECT_EQ(frame[5] >> 1, sd_crc7(frame, 5));
  EXPECT_EQ(sd_crc7(frame, 0), 0);
}

TEST(SdProtocol, Crc16MatchesSpecExampleAndReference) {
  const std::vector<uint8_t> ones(512, 0xFF);
  EXPECT_EQ(sd_crc16(ones.data(), ones.size()), 0x7FA1);  // SD spec: 512 bytes of 0xFF
  const uint8_t check[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(sd_crc16(check, sizeof check), 0x31C3);  // CRC-16/XMODEM check value
  std::vector<uint8_t> block(512);
  uint32_t x = 12345;
  for (int trial = 0; trial < 20; ++trial) {
    for (uint8_t& b : block) {
      x = x * 1103515245u + 12345u;
      b = static_cast<uint8_t>(x >> 16);
    }
    ASSERT_EQ(sd_crc16(block.data(), block.size()), crc16_reference(block)) << trial;
  }
}
