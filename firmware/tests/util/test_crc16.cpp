// SPDX-License-Identifier: MIT
#include "rover/util/crc16.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

using rover::util::crc16;
using rover::util::crc16_finish;
using rover::util::crc16_update;
using rover::util::kCrc16Init;
using rover::util::kCrc16MaxCodewordHd5;
using rover::util::kCrc16Poly;

namespace {

// Independent reference: long division of the message (times x^16) by the generator, bit by bit,
// with init/xorout applied as the CRC model defines them.
uint16_t reference_crc(const std::vector<uint8_t>& data, uint32_t generator, uint16_t init, uint16_t xorout) {
  std::vector<int> bits;
  for (uint8_t byte : data) {
    for (int b = 7; b >= 0; --b) bits.push_back((byte >> b) & 1);
  }
  // Preloading the register with init is XORing init * x^n into the augmented message (the
  // message followed by 16 zero bits): its first 16 bits, even for a message shorter than that.
  for (int b = 0; b < 16; ++b) bits.push_back(0);
  for (int b = 0; b < 16; ++b) bits[static_cast<size_t>(b)] ^= (init >> (15 - b)) & 1;
  for (size_t i = 0; i + 16 < bits.size(); ++i) {
    if (bits[i]) {
      for (int k = 0; k <= 16; ++k) bits[i + k] ^= static_cast<int>((generator >> (16 - k)) & 1u);
    }
  }
  uint16_t rem = 0;
  for (size_t i = bits.size() - 16; i < bits.size(); ++i) rem = static_cast<uint16_t>((rem << 1) | bits[i]);
  return static_cast<uint16_t>(rem ^ xorout);
}

// Syndrome of a single flipped bit at codeword position p (p = 0: last bit sent): x^p mod g.
std::vector<uint16_t> bit_syndromes(size_t nbits) {
  std::vector<uint16_t> s(nbits);
  uint16_t v = 1;
  for (size_t p = 0; p < nbits; ++p) {
    s[p] = v;
    v = (v & 0x8000u) != 0 ? static_cast<uint16_t>((v << 1) ^ kCrc16Poly) : static_cast<uint16_t>(v << 1);
  }
  return s;
}

// A codeword: data followed by its CRC, high byte first (as the link sends it).
std::vector<uint8_t> codeword(std::vector<uint8_t> data) {
  const uint16_t c = crc16(data.data(), data.size());
  data.push_back(static_cast<uint8_t>(c >> 8));
  data.push_back(static_cast<uint8_t>(c & 0xFFu));
  return data;
}

bool is_codeword(const std::vector<uint8_t>& w) {
  const size_t n = w.size() - 2;
  return crc16(w.data(), n) == static_cast<uint16_t>((w[n] << 8) | w[n + 1]);
}

// Fraction of corrupted frames a CRC lets through under the simulator's link fault (each of the
// n_bytes bytes XORed with a uniform non-zero mask with probability p). Exact, by the MacWilliams
// identity over byte symbols: the code's dual has only 2^width words d, and
//   P(undetected) = 2^-width * sum_d (1 - 256 p / 255)^z(d) - (1 - p)^n,
// z(d) = non-zero bytes of d; d's bit at codeword position k is parity(u & x^k mod g).
double undetected_fraction(uint32_t poly, int width, size_t n_bytes, double p) {
  const uint32_t top = 1u << (width - 1), mask = (1u << width) - 1u;
  std::vector<uint32_t> syn(n_bytes * 8);
  uint32_t v = 1;
  for (auto& sk : syn) {
    sk = v;
    v = (v & top) != 0 ? ((v << 1) ^ poly) & mask : (v << 1) & mask;
  }
  const double base = 1.0 - 256.0 * p / 255.0;
  double sum = 0.0;
  for (uint32_t u = 0; u <= mask; ++u) {
    int z = 0;
    for (size_t byte = 0; byte < n_bytes; ++byte) {
      bool nonzero = false;
      for (size_t b = 0; b < 8 && !nonzero; ++b) nonzero = (__builtin_popcount(u & syn[byte * 8 + b]) & 1) != 0;
      z += nonzero ? 1 : 0;
    }
    sum += std::pow(base, z);
  }
  const double clean = std::pow(1.0 - p, static_cast<double>(n_bytes));
  return (sum / static_cast<double>(mask + 1u) - clean) / (1.0 - clean);
}

}  // namespace

TEST(Crc16, CheckValue) {
  const uint8_t msg[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(crc16(msg, sizeof msg), 0x8CB7);
}

TEST(Crc16, EmptyInputIsInitXorOut) { EXPECT_EQ(crc16(nullptr, 0), 0xFFFF); }

TEST(Crc16, MatchesLongDivisionReference) {
  std::mt19937 rng(1234);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<uint8_t> data(static_cast<size_t>(trial % 40) + 1);
    for (auto& b : data) b = static_cast<uint8_t>(rng());
    EXPECT_EQ(crc16(data.data(), data.size()), reference_crc(data, 0x1C107u, 0xFFFF, 0x0000)) << "trial " << trial;
  }
}

TEST(Crc16, IncrementalEqualsOneShot) {
  const uint8_t msg[] = {0x02, 0x11, 0xFE, 0x00, 0x80, 0x7F, 0x55};
  uint16_t reg = kCrc16Init;
  for (uint8_t b : msg) reg = crc16_update(reg, b);
  EXPECT_EQ(crc16_finish(reg), crc16(msg, sizeof msg));
}

TEST(Crc16, AllZeroAndAllOnesBuffersAreNotValidCodewords) {
  // Bus stuck low, or idle high (Wire reads 0xFF when the slave does not drive SDA), must not look
  // like data followed by its CRC at any frame length: header + CRC (5) .. the Wire buffer (32).
  for (size_t n = 5; n <= 32; ++n) {
    EXPECT_FALSE(is_codeword(std::vector<uint8_t>(n, 0x00))) << n;
    EXPECT_FALSE(is_codeword(std::vector<uint8_t>(n, 0xFF))) << n;
  }
}

TEST(Crc16, HammingDistance5UpTo32ByteCodewords) {
  // If the syndromes of all single bits and all pairs of bits are non-zero and pairwise distinct,
  // no error of weight 1..4 has syndrome 0 (a weight-3 or -4 error would be two equal entries).
  const size_t nbits = kCrc16MaxCodewordHd5 * 8;
  const std::vector<uint16_t> s = bit_syndromes(nbits);
  std::vector<uint8_t> seen(65536, 0);
  seen[0] = 1;
  size_t clashes = 0;
  for (size_t i = 0; i < nbits; ++i) {
    clashes += seen[s[i]]++;
    for (size_t j = i + 1; j < nbits; ++j) clashes += seen[s[i] ^ s[j]]++;
  }
  EXPECT_EQ(clashes, 0u);
}

TEST(Crc16, HammingDistanceEndsAt257Bits) {
  // x has order 257 modulo the generator: two flipped bits 257 apart pass, so a 33-byte codeword
  // would have HD 2. kMaxFrameSizeHd5 (frame_codec.h) keeps every frame at 32 bytes or fewer.
  const std::vector<uint16_t> s = bit_syndromes(258);
  for (size_t p = 1; p < 257; ++p) ASSERT_NE(s[p], 1u) << p;
  EXPECT_EQ(s[257], 1u);
}

TEST(Crc16, WeightFiveErrorsAtTheSensorFrameLength) {
  // HD is exactly 5 at 31 bytes; the number of undetected 5-bit patterns, counted here by matching
  // each triple's syndrome with the one pair (pair syndromes are distinct, see above) that has it,
  // must agree with the weight distribution derived in docs/protocol.md (MacWilliams): 117620 of
  // C(248,5) = 7.5e9, i.e. 1.6e-5, as for a random 16-bit check.
  const size_t nbits = 31 * 8;
  const std::vector<uint16_t> s = bit_syndromes(nbits);
  std::vector<int32_t> pair_of(65536, -1);
  for (size_t i = 0; i < nbits; ++i) {
    for (size_t j = i + 1; j < nbits; ++j) pair_of[s[i] ^ s[j]] = static_cast<int32_t>(i * nbits + j);
  }
  uint64_t splits = 0;
  for (size_t a = 0; a < nbits; ++a) {
    for (size_t b = a + 1; b < nbits; ++b) {
      const uint16_t ab = static_cast<uint16_t>(s[a] ^ s[b]);
      for (size_t c = b + 1; c < nbits; ++c) {
        const int32_t p = pair_of[ab ^ s[c]];
        if (p < 0) continue;
        const size_t i = static_cast<size_t>(p) / nbits, j = static_cast<size_t>(p) % nbits;
        if (i != a && i != b && i != c && j != a && j != b && j != c) ++splits;
      }
    }
  }
  EXPECT_EQ(splits % 10, 0u);  // each 5-bit pattern splits into a triple and a pair 10 ways
  EXPECT_EQ(splits / 10, 117620u);
}

TEST(Crc16, DetectsEveryBurstUpTo16Bits) {
  // Bursts of exactly 16 bits (both ends set) at every offset, including across the data/CRC
  // boundary, through the real CRC on a 31-byte codeword.
  std::vector<uint8_t> data(29);
  for (size_t i = 0; i < data.size(); ++i) data[i] = static_cast<uint8_t>(i * 37 + 11);
  const std::vector<uint8_t> good = codeword(data);
  std::mt19937 rng(5);
  for (size_t start = 0; start + 16 <= good.size() * 8; ++start) {
    for (int trial = 0; trial < 64; ++trial) {
      const uint32_t pattern = 0x8001u | (static_cast<uint32_t>(rng()) & 0x7FFEu);
      std::vector<uint8_t> w = good;
      for (size_t k = 0; k < 16; ++k) {
        if ((pattern >> (15 - k)) & 1u) w[(start + k) / 8] ^= static_cast<uint8_t>(0x80u >> ((start + k) % 8));
      }
      ASSERT_FALSE(is_codeword(w)) << "start " << start << " pattern " << pattern;
    }
  }
}

TEST(Crc16, UndetectedFractionUnderTheSimulatorFaultModel) {
  // The numbers of docs/protocol.md (checked there against 2e7 Monte Carlo frames): the CRC-16 at
  // the SensorFrame's 31 bytes, the CRC-8 of protocol version 1 at its 30, and 0x5935, the
  // catalogued polynomial of the same HD-5 family.
  EXPECT_NEAR(undetected_fraction(kCrc16Poly, 16, 31, 0.05), 6.93e-6, 0.02e-6);
  EXPECT_NEAR(undetected_fraction(kCrc16Poly, 16, 31, 0.01), 1.42e-6, 0.01e-6);
  EXPECT_NEAR(undetected_fraction(0x5935u, 16, 31, 0.05), 1.56e-5, 0.01e-5);
  EXPECT_NEAR(undetected_fraction(0x1Du, 8, 30, 0.05), 2.23e-3, 0.01e-3);
}
