// SPDX-License-Identifier: MIT
#include "sim/link/link_channel.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "rover/link/frame_codec.h"

using rover::sim::LinkChannel;
using rover::sim::LinkFrame;
using rover::sim::LinkParams;
using rover::sim::LinkWindow;

namespace {

std::vector<std::uint8_t> sensor_frame_bytes(std::uint8_t seq) {
  rover::link::SensorFrame f;
  f.seq = seq;
  f.t_ms = 1000u + seq;
  f.v_left_m_s = 0.25f;
  f.v_right_m_s = 0.3f;
  f.yaw_rad = 0.5f;
  std::vector<std::uint8_t> buf(rover::link::kSensorFrameSize);
  EXPECT_EQ(rover::link::encode_sensor_frame(f, buf.data(), buf.size()), buf.size());
  return buf;
}

}  // namespace

TEST(LinkChannel, DeliversIntactAfterLatency) {
  LinkParams p;
  p.latency_us = 700;
  LinkChannel ch(p, 1);
  const auto bytes = sensor_frame_bytes(3);
  ch.send(10000, bytes.data(), bytes.size());
  LinkFrame f;
  EXPECT_FALSE(ch.receive(10699, &f));
  ASSERT_TRUE(ch.receive(10700, &f));
  EXPECT_FALSE(f.corrupted);
  ASSERT_EQ(f.size, bytes.size());
  EXPECT_EQ(std::vector<std::uint8_t>(f.bytes, f.bytes + f.size), bytes);
  EXPECT_FALSE(ch.receive(20000, &f));
  EXPECT_EQ(ch.stats().sent, 1u);
  EXPECT_EQ(ch.stats().delivered, 1u);
}

TEST(LinkChannel, KeepsOrderAndCutsOversizedTransfers) {
  LinkParams p;
  p.latency_us = 0;
  LinkChannel ch(p, 1);
  std::vector<std::uint8_t> big(40, 0xAB);
  ch.send(5, big.data(), big.size());
  const auto a = sensor_frame_bytes(1);
  ch.send(5, a.data(), a.size());
  LinkFrame f;
  ASSERT_TRUE(ch.receive(5, &f));
  EXPECT_EQ(f.size, rover::link::kWireBufferSize);
  ASSERT_TRUE(ch.receive(5, &f));
  EXPECT_EQ(f.bytes[2], 1u);
}

TEST(LinkChannel, OverflowDropsAndCounts) {
  LinkParams p;
  p.latency_us = 1000;
  LinkChannel ch(p, 1);
  const auto a = sensor_frame_bytes(1);
  for (std::size_t i = 0; i < LinkChannel::kCapacity + 3; ++i) ch.send(0, a.data(), a.size());
  EXPECT_EQ(ch.stats().overflowed, 3u);
  EXPECT_EQ(ch.in_flight(), LinkChannel::kCapacity);
}

TEST(LinkChannel, BlackoutLosesEveryFrameInsideTheWindowOnly) {
  LinkParams p;
  p.latency_us = 0;
  p.blackouts.push_back(LinkWindow{1.0, 1.5});
  LinkChannel ch(p, 1);
  const auto a = sensor_frame_bytes(1);
  int received = 0;
  LinkFrame f;
  for (std::uint64_t t_us = 0; t_us < 2000000; t_us += 20000) {
    ch.send(t_us, a.data(), a.size());
    const bool got = ch.receive(t_us, &f);
    const bool inside = t_us >= 1000000 && t_us < 1500000;
    EXPECT_EQ(got, !inside) << "t_us=" << t_us;
    received += got ? 1 : 0;
  }
  EXPECT_EQ(ch.stats().blacked_out, 25u);
  EXPECT_EQ(received, 75);
  EXPECT_TRUE(ch.blackout_at(1.2));
  EXPECT_FALSE(ch.blackout_at(1.5));
}

TEST(LinkChannel, FrameLossRateIsHonoured) {
  LinkParams p;
  p.frame_loss_rate = 0.2;
  LinkChannel ch(p, 42);
  const auto a = sensor_frame_bytes(1);
  const int n = 20000;
  for (int i = 0; i < n; ++i) ch.send(static_cast<std::uint64_t>(i) * 1000u, a.data(), a.size());
  const double rate = static_cast<double>(ch.stats().lost) / n;
  EXPECT_NEAR(rate, 0.2, 0.015);  // ~5 sigma of a binomial(20000, 0.2)
}

TEST(LinkChannel, CorruptionChangesBytesAndNeverFixesTheCrc) {
  LinkParams p;
  p.latency_us = 0;
  p.byte_error_rate = 0.05;
  LinkChannel ch(p, 7);
  const auto a = sensor_frame_bytes(9);
  int corrupted = 0;
  int rejected = 0;
  int accepted_corrupted = 0;
  const int n = 5000;
  LinkFrame f;
  for (int i = 0; i < n; ++i) {
    ch.send(static_cast<std::uint64_t>(i), a.data(), a.size());
    ASSERT_TRUE(ch.receive(static_cast<std::uint64_t>(i), &f));
    int diff = 0;
    for (std::size_t k = 0; k < a.size(); ++k) diff += f.bytes[k] != a[k] ? 1 : 0;
    EXPECT_EQ(f.corrupted, diff > 0);
    if (!f.corrupted) continue;
    ++corrupted;
    const auto st = rover::link::check_frame(f.bytes, f.size, nullptr, nullptr);
    if (st != rover::link::DecodeStatus::kOk) {
      ++rejected;
    } else {
      ++accepted_corrupted;
    }
  }
  // P(frame corrupted) = 1 - 0.95^31 = 0.796 (31-byte SensorFrame).
  EXPECT_NEAR(static_cast<double>(corrupted) / n, 1.0 - std::pow(0.95, static_cast<double>(a.size())), 0.03);
  EXPECT_EQ(static_cast<std::uint64_t>(corrupted), ch.stats().corrupted);
  // Every corrupted frame fails the checks: the CRC-16 passes ~7e-6 of these patterns (CRC-8 let
  // ~1/450 through), so ~0.03 are expected among the ~4000 here.
  EXPECT_EQ(rejected, corrupted);
  EXPECT_EQ(accepted_corrupted, 0);
}

TEST(LinkChannel, CorruptionWindowLimitsTheFaultInTime) {
  LinkParams p;
  p.latency_us = 0;
  p.byte_error_rate = 1.0;
  p.byte_error_start_s = 1.0;
  p.byte_error_end_s = 2.0;
  LinkChannel ch(p, 3);
  const auto a = sensor_frame_bytes(1);
  LinkFrame f;
  for (std::uint64_t t_us : {0ull, 999999ull, 1000000ull, 1999999ull, 2000000ull}) {
    ch.send(t_us, a.data(), a.size());
    ASSERT_TRUE(ch.receive(t_us, &f));
    const bool inside = t_us >= 1000000 && t_us < 2000000;
    EXPECT_EQ(f.corrupted, inside) << t_us;
    if (inside) {
      for (std::size_t k = 0; k < a.size(); ++k) EXPECT_NE(f.bytes[k], a[k]);  // rate 1: every byte
    }
  }
}

TEST(LinkChannel, SameSeedSameBytes) {
  LinkParams p;
  p.byte_error_rate = 0.1;
  p.frame_loss_rate = 0.1;
  LinkChannel c1(p, 99), c2(p, 99), c3(p, 100);
  const auto a = sensor_frame_bytes(1);
  bool differs_from_other_seed = false;
  for (int i = 0; i < 500; ++i) {
    const std::uint64_t t = static_cast<std::uint64_t>(i) * 1000u;
    c1.send(t, a.data(), a.size());
    c2.send(t, a.data(), a.size());
    c3.send(t, a.data(), a.size());
    LinkFrame f1, f2, f3;
    const bool g1 = c1.receive(t + 1000, &f1);
    const bool g2 = c2.receive(t + 1000, &f2);
    const bool g3 = c3.receive(t + 1000, &f3);
    ASSERT_EQ(g1, g2);
    if (g1) {
      ASSERT_EQ(0, std::memcmp(f1.bytes, f2.bytes, f1.size));
    }
    if (g1 != g3 || (g1 && std::memcmp(f1.bytes, f3.bytes, f1.size) != 0)) differs_from_other_seed = true;
  }
  EXPECT_TRUE(differs_from_other_seed);
}

TEST(LinkChannel, RejectsBadParameters) {
  LinkParams p;
  p.byte_error_rate = 1.5;
  EXPECT_THROW(LinkChannel(p, 1), std::invalid_argument);
  p = LinkParams();
  p.frame_loss_rate = std::nan("");
  EXPECT_THROW(LinkChannel(p, 1), std::invalid_argument);
  p = LinkParams();
  p.blackouts.push_back(LinkWindow{-1.0, 1.0});
  EXPECT_THROW(LinkChannel(p, 1), std::invalid_argument);
}
