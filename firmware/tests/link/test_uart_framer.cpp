// SPDX-License-Identifier: MIT
#include "rover/link/uart_framer.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "rover/link/frame_codec.h"

using namespace rover::link;

namespace {

std::vector<uint8_t> cobs(const std::vector<uint8_t>& in) {
  std::vector<uint8_t> out(cobs_max_encoded_size(in.size()));
  const size_t n = cobs_encode(in.data(), in.size(), out.data(), out.size());
  EXPECT_GT(n, 0u);
  out.resize(n);
  return out;
}

std::vector<uint8_t> uart(const std::vector<uint8_t>& frame) {
  std::vector<uint8_t> out(kUartMaxEncodedSize + 8);
  const size_t n = uart_encode_frame(frame.data(), frame.size(), out.data(), out.size());
  EXPECT_GT(n, 0u);
  out.resize(n);
  return out;
}

// Feed a byte stream; collect every completed packet.
std::vector<std::vector<uint8_t>> feed(UartDeframer* d, const std::vector<uint8_t>& bytes) {
  std::vector<std::vector<uint8_t>> packets;
  for (uint8_t b : bytes) {
    if (d->push(b)) packets.emplace_back(d->packet(), d->packet() + d->packet_size());
  }
  return packets;
}

std::vector<uint8_t> sensor_frame(uint8_t seq) {
  SensorFrame f;
  f.seq = seq;
  f.t_ms = 1000u * seq;
  f.v_left_m_s = 0.25f;
  f.sonar_middle_m = 1.0f;  // the encoded frame contains zero bytes, which COBS must remove
  std::vector<uint8_t> b(kSensorFrameSize);
  EXPECT_EQ(encode_sensor_frame(f, b.data(), b.size()), kSensorFrameSize);
  return b;
}

}  // namespace

TEST(UartFramer, CobsKnownVectors) {
  // Examples from the COBS paper / Wikipedia.
  EXPECT_EQ(cobs({0x00}), (std::vector<uint8_t>{0x01, 0x01}));
  EXPECT_EQ(cobs({0x00, 0x00}), (std::vector<uint8_t>{0x01, 0x01, 0x01}));
  EXPECT_EQ(cobs({0x11, 0x22, 0x00, 0x33}), (std::vector<uint8_t>{0x03, 0x11, 0x22, 0x02, 0x33}));
  EXPECT_EQ(cobs({0x11, 0x22, 0x33, 0x44}), (std::vector<uint8_t>{0x05, 0x11, 0x22, 0x33, 0x44}));
  EXPECT_EQ(cobs({0x11, 0x00, 0x00, 0x00}), (std::vector<uint8_t>{0x02, 0x11, 0x01, 0x01, 0x01}));
  EXPECT_EQ(cobs({}), (std::vector<uint8_t>{0x01}));
}

TEST(UartFramer, EncodedPacketHasNoZeroInside) {
  const auto frame = sensor_frame(3);
  const auto wire = uart(frame);
  ASSERT_GE(wire.size(), 3u);
  EXPECT_EQ(wire.front(), 0);
  EXPECT_EQ(wire.back(), 0);
  for (size_t i = 1; i + 1 < wire.size(); ++i) EXPECT_NE(wire[i], 0) << i;
  EXPECT_LE(wire.size(), kUartMaxEncodedSize);
}

TEST(UartFramer, RoundTripsFramesBackToBack) {
  UartDeframer d;
  std::vector<uint8_t> stream;
  for (uint8_t s = 0; s < 10; ++s) {
    const auto w = uart(sensor_frame(s));
    stream.insert(stream.end(), w.begin(), w.end());
  }
  const auto packets = feed(&d, stream);
  ASSERT_EQ(packets.size(), 10u);
  for (uint8_t s = 0; s < 10; ++s) {
    EXPECT_EQ(packets[s], sensor_frame(s));
    SensorFrame f;
    EXPECT_EQ(decode_sensor_frame(packets[s].data(), packets[s].size(), &f), DecodeStatus::kOk);
    EXPECT_EQ(f.seq, s);
  }
  EXPECT_EQ(d.counters().packets, 10u);
  EXPECT_EQ(d.counters().malformed, 0u);
}

TEST(UartFramer, RoundTripsArbitraryPayloads) {
  std::mt19937 rng(7);
  UartDeframer d;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<uint8_t> p(static_cast<size_t>(1 + trial % kUartMaxPacketSize));
    for (auto& b : p) b = (rng() % 4 == 0) ? 0 : static_cast<uint8_t>(rng());
    const auto packets = feed(&d, uart(p));
    ASSERT_EQ(packets.size(), 1u) << trial;
    EXPECT_EQ(packets[0], p) << trial;
  }
}

TEST(UartFramer, ResynchronisesAfterGarbage) {
  std::mt19937 rng(99);
  for (int trial = 0; trial < 50; ++trial) {
    UartDeframer d;
    std::vector<uint8_t> stream;
    // Garbage of random length and content, zeros included, possibly a partial frame.
    const size_t n = rng() % 100;
    for (size_t i = 0; i < n; ++i) stream.push_back(static_cast<uint8_t>(rng()));
    const auto partial = uart(sensor_frame(1));
    stream.insert(stream.end(), partial.begin(), partial.begin() + static_cast<std::ptrdiff_t>(rng() % partial.size()));
    for (uint8_t s = 10; s < 13; ++s) {
      const auto w = uart(sensor_frame(s));
      stream.insert(stream.end(), w.begin(), w.end());
    }
    // Every frame after the garbage is recovered intact; garbage never decodes as a frame.
    std::vector<uint8_t> seqs;
    for (const auto& p : feed(&d, stream)) {
      SensorFrame f;
      if (decode_sensor_frame(p.data(), p.size(), &f) == DecodeStatus::kOk) seqs.push_back(f.seq);
    }
    ASSERT_GE(seqs.size(), 3u) << trial;
    EXPECT_EQ(std::vector<uint8_t>(seqs.end() - 3, seqs.end()), (std::vector<uint8_t>{10, 11, 12})) << trial;
  }
}

TEST(UartFramer, LongGarbageWithoutDelimiterOverflowsThenRecovers) {
  UartDeframer d;
  std::vector<uint8_t> stream(500, 0x55);  // no zero: one endless "packet"
  const auto w = uart(sensor_frame(42));
  stream.insert(stream.end(), w.begin(), w.end());
  const auto packets = feed(&d, stream);
  ASSERT_EQ(packets.size(), 1u);
  EXPECT_EQ(packets[0], sensor_frame(42));
  EXPECT_EQ(d.counters().overflows, 1u);
}

TEST(UartFramer, TruncatedBlockIsMalformed) {
  UartDeframer d;
  // Code byte 0x05 promises 4 data bytes, the delimiter comes after 2.
  EXPECT_TRUE(feed(&d, {0x00, 0x05, 0x11, 0x22, 0x00}).empty());
  EXPECT_EQ(d.counters().malformed, 1u);
  // And the next packet is fine.
  const auto packets = feed(&d, {0x03, 0x11, 0x22, 0x02, 0x33, 0x00});
  ASSERT_EQ(packets.size(), 1u);
  EXPECT_EQ(packets[0], (std::vector<uint8_t>{0x11, 0x22, 0x00, 0x33}));
}

TEST(UartFramer, RepeatedDelimitersAreIgnored) {
  UartDeframer d;
  EXPECT_TRUE(feed(&d, {0, 0, 0, 0}).empty());
  EXPECT_EQ(d.counters().packets, 0u);
  EXPECT_EQ(d.counters().malformed, 0u);
}

TEST(UartFramer, EncodeRefusesSmallBuffer) {
  const auto frame = sensor_frame(1);
  std::vector<uint8_t> out(kUartMaxEncodedSize, 0xEE);
  EXPECT_EQ(uart_encode_frame(frame.data(), frame.size(), out.data(), frame.size() + 2), 0u);
  EXPECT_EQ(cobs_encode(frame.data(), frame.size(), out.data(), frame.size()), 0u);
  EXPECT_EQ(uart_encode_frame(frame.data(), frame.size(), out.data(), out.size()), frame.size() + 3);
}

TEST(UartFramer, ResetDropsPartialPacket) {
  UartDeframer d;
  const auto w = uart(sensor_frame(5));
  feed(&d, std::vector<uint8_t>(w.begin(), w.begin() + 10));
  d.reset();
  const auto packets = feed(&d, std::vector<uint8_t>(w.begin() + 10, w.end()));
  EXPECT_TRUE(packets.empty() || packets[0] != sensor_frame(5));
  EXPECT_EQ(feed(&d, w).size(), 1u);
}
