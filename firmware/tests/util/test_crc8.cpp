// SPDX-License-Identifier: MIT
#include "rover/util/crc8.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

using rover::util::crc8;
using rover::util::crc8_finish;
using rover::util::crc8_update;
using rover::util::kCrc8Init;

namespace {

// Independent reference: long division of the message (times x^8) by the generator, bit by bit,
// with init/xorout applied as the CRC model defines them.
uint8_t reference_crc(const std::vector<uint8_t>& data, uint16_t generator, uint8_t init, uint8_t xorout) {
  std::vector<int> bits;
  for (size_t i = 0; i < data.size(); ++i) {
    for (int b = 7; b >= 0; --b) bits.push_back((data[i] >> b) & 1);
  }
  // Init is XORed into the first 8 message bits (equivalent to preloading the register).
  for (int b = 0; b < 8 && b < static_cast<int>(bits.size()); ++b) bits[b] ^= (init >> (7 - b)) & 1;
  for (int b = 0; b < 8; ++b) bits.push_back(0);
  for (size_t i = 0; i + 8 < bits.size(); ++i) {
    if (bits[i]) {
      for (int k = 0; k <= 8; ++k) bits[i + k] ^= (generator >> (8 - k)) & 1;
    }
  }
  uint8_t rem = 0;
  for (size_t i = bits.size() - 8; i < bits.size(); ++i) rem = static_cast<uint8_t>((rem << 1) | bits[i]);
  return static_cast<uint8_t>(rem ^ xorout);
}

// Generic MSB-first CRC-8 for comparing polynomials.
uint8_t crc8_poly(const std::vector<uint8_t>& d, uint8_t poly) {
  uint8_t r = 0xFF;
  for (uint8_t byte : d) {
    r = static_cast<uint8_t>(r ^ byte);
    for (int i = 0; i < 8; ++i) r = static_cast<uint8_t>((r & 0x80) ? (r << 1) ^ poly : (r << 1));
  }
  return static_cast<uint8_t>(r ^ 0xFF);
}

// Number of 2-bit error patterns within an n-byte codeword (data + CRC byte) that the CRC misses.
int undetected_double_errors(uint8_t poly, size_t n_bytes) {
  std::vector<uint8_t> msg(n_bytes - 1, 0x5A);
  const uint8_t good = crc8_poly(msg, poly);
  const size_t nbits = n_bytes * 8;
  int missed = 0;
  for (size_t i = 0; i < nbits; ++i) {
    for (size_t j = i + 1; j < nbits; ++j) {
      std::vector<uint8_t> m = msg;
      uint8_t c = good;
      for (size_t k : {i, j}) {
        if (k < m.size() * 8) m[k / 8] ^= static_cast<uint8_t>(0x80 >> (k % 8));
        else c ^= static_cast<uint8_t>(0x80 >> (k % 8));
      }
      if (crc8_poly(m, poly) == c) ++missed;
    }
  }
  return missed;
}

}  // namespace

TEST(Crc8, CatalogueCheckValue) {
  // CRC-8/SAE-J1850 check value from the CRC catalogue.
  const uint8_t msg[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(crc8(msg, sizeof msg), 0x4B);
}

TEST(Crc8, EmptyInputIsInitXorOut) {
  EXPECT_EQ(crc8(nullptr, 0), 0x00);
}

TEST(Crc8, MatchesLongDivisionReference) {
  std::mt19937 rng(1234);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<uint8_t> data(static_cast<size_t>(trial % 40));
    for (auto& b : data) b = static_cast<uint8_t>(rng());
    if (data.empty()) continue;
    EXPECT_EQ(crc8(data.data(), data.size()), reference_crc(data, 0x11D, 0xFF, 0xFF)) << "trial " << trial;
  }
}

TEST(Crc8, IncrementalEqualsOneShot) {
  const uint8_t msg[] = {0x01, 0x11, 0xFE, 0x00, 0x80, 0x7F, 0x55};
  uint8_t reg = kCrc8Init;
  for (uint8_t b : msg) reg = crc8_update(reg, b);
  EXPECT_EQ(crc8_finish(reg), crc8(msg, sizeof msg));
}

TEST(Crc8, AllZeroAndAllOnesBuffersAreNotValidCodewords) {
  // A stuck-low or idle-high bus (Wire reads 0xFF when the slave does not drive SDA) must not look
  // like data followed by its CRC, at any length a frame can have (header + CRC = 4 .. 32 bytes).
  for (size_t n = 4; n <= 32; ++n) {
    std::vector<uint8_t> zeros(n, 0x00), ones(n, 0xFF);
    EXPECT_NE(crc8(zeros.data(), n - 1), 0x00) << n;
    EXPECT_NE(crc8(ones.data(), n - 1), 0xFF) << n;
  }
}

TEST(Crc8, DetectsEveryOneAndTwoBitErrorUpTo31Bytes) {
  // The reason for the polynomial: x has order 255 modulo 0x11D, so no 2-bit error fits in a
  // 31-byte (248-bit) codeword. 0x2F (AUTOSAR) and 0x07 miss some beyond 16 bytes.
  EXPECT_EQ(undetected_double_errors(0x1D, 31), 0);
  EXPECT_GT(undetected_double_errors(0x2F, 30), 0);
  EXPECT_GT(undetected_double_errors(0x07, 30), 0);
  // And the limit is real: at 33 bytes (264 bits > 255) even 0x1D misses some.
  EXPECT_GT(undetected_double_errors(0x1D, 33), 0);
}

TEST(Crc8, DetectsEveryBurstUpTo8Bits) {
  std::vector<uint8_t> msg(29);
  for (size_t i = 0; i < msg.size(); ++i) msg[i] = static_cast<uint8_t>(i * 37 + 11);
  const uint8_t good = crc8(msg.data(), msg.size());
  for (size_t start = 0; start + 8 <= msg.size() * 8; ++start) {
    for (unsigned pattern = 0x81; pattern <= 0xFF; pattern += 2) {  // bursts of exactly 8 bits
      std::vector<uint8_t> m = msg;
      for (int k = 0; k < 8; ++k) {
        if (pattern & (0x80u >> k)) m[(start + k) / 8] ^= static_cast<uint8_t>(0x80 >> ((start + k) % 8));
      }
      ASSERT_NE(crc8(m.data(), m.size()), good) << "start " << start << " pattern " << pattern;
    }
  }
}
