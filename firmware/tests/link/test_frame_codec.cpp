// SPDX-License-Identifier: MIT
#include "rover/link/frame_codec.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "rover/util/byte_codec.h"
#include "rover/util/crc16.h"
#include "rover/util/crc8.h"

using namespace rover::link;

namespace {

constexpr float kPi = 3.14159265358979f;
constexpr float kAngleLsb = kPi / 32768.0f;

SensorFrame sample_sensor() {
  SensorFrame f;
  f.seq = 0x42;
  f.t_ms = 0x01020304u;
  f.v_left_m_s = 1.234f;
  f.v_right_m_s = -0.5f;
  f.ticks_left = 300;
  f.ticks_right = -2;
  f.yaw_rate_rad_s = 0.1f;
  f.yaw_rad = kPi / 2.0f;
  f.compass_yaw_rad = -kPi / 2.0f;
  f.compass_valid = true;
  f.gyro_valid = true;
  f.sonar_left_m = 0.25f;
  f.sonar_middle_m = 4.0f;
  f.sonar_right_m = 0.0f;
  f.sonar_left_status = SonarStatus::kOk;
  f.sonar_middle_status = SonarStatus::kTooFar;
  f.sonar_right_status = SonarStatus::kTimeout;
  f.line_code = 2;
  return f;
}

GpsFrame sample_gps() {
  GpsFrame f;
  f.seq = 7;
  f.t_ms = 123456;
  f.lat_e7 = 503777990;    // 50.3777990 deg N
  f.lon_e7 = -41268230;    // 4.1268230 deg W
  f.quality = 1;
  f.satellites = 9;
  f.hdop = 0.9f;
  f.age_ms = 120;
  return f;
}

StatusFrame sample_status() {
  StatusFrame f;
  f.seq = 200;
  f.ack_seq = 0x41;
  f.t_ms = 99999;
  f.x_m = 1.23f;
  f.y_m = -4.56f;
  f.yaw_rad = 0.75f;
  f.v_cmd_m_s = 0.3f;
  f.yaw_rate_cmd_rad_s = -0.2f;
  f.pwm_left = 120;
  f.pwm_right = 255;
  f.dir_left = MotorDirection::kForward;
  f.dir_right = MotorDirection::kBackward;
  f.mode = Mode::kLine;
  f.observer = ObserverKind::kEkf;
  f.failsafe = true;
  f.guidance_state = 5;
  f.target_x_m = 4.0f;
  f.target_y_m = -1.5f;
  return f;
}

std::vector<uint8_t> encode(const SensorFrame& f) {
  std::vector<uint8_t> b(kSensorFrameSize);
  EXPECT_EQ(encode_sensor_frame(f, b.data(), b.size()), kSensorFrameSize);
  return b;
}
std::vector<uint8_t> encode(const GpsFrame& f) {
  std::vector<uint8_t> b(kGpsFrameSize);
  EXPECT_EQ(encode_gps_frame(f, b.data(), b.size()), kGpsFrameSize);
  return b;
}
std::vector<uint8_t> encode(const StatusFrame& f) {
  std::vector<uint8_t> b(kStatusFrameSize);
  EXPECT_EQ(encode_status_frame(f, b.data(), b.size()), kStatusFrameSize);
  return b;
}

// Recompute the trailing CRC (high byte first) so that a deliberately altered frame reaches the
// later checks.
void resign(std::vector<uint8_t>* b) {
  const size_t n = b->size() - kCrcSize;
  const uint16_t crc = rover::util::crc16(b->data(), n);
  (*b)[n] = static_cast<uint8_t>(crc >> 8);
  (*b)[n + 1] = static_cast<uint8_t>(crc & 0xFFu);
}

// Any of the three decoders by frame type.
DecodeStatus decode_as(FrameType type, const std::vector<uint8_t>& b) {
  switch (type) {
    case FrameType::kSensor: { SensorFrame f; return decode_sensor_frame(b.data(), b.size(), &f); }
    case FrameType::kGps: { GpsFrame f; return decode_gps_frame(b.data(), b.size(), &f); }
    case FrameType::kStatus: { StatusFrame f; return decode_status_frame(b.data(), b.size(), &f); }
  }
  return DecodeStatus::kOk;
}

std::vector<std::pair<FrameType, std::vector<uint8_t>>> all_samples() {
  return {{FrameType::kSensor, encode(sample_sensor())},
          {FrameType::kGps, encode(sample_gps())},
          {FrameType::kStatus, encode(sample_status())}};
}

}  // namespace

TEST(FrameCodec, SizesFitOneWireTransfer) {
  EXPECT_LE(kSensorFrameSize, kWireBufferSize);
  EXPECT_LE(kStatusFrameSize, kWireBufferSize);
  EXPECT_LE(kGpsFrameSize, kWireBufferSize);
  EXPECT_EQ(frame_size(static_cast<uint8_t>(FrameType::kSensor)), kSensorFrameSize);
  EXPECT_EQ(frame_size(static_cast<uint8_t>(FrameType::kGps)), kGpsFrameSize);
  EXPECT_EQ(frame_size(static_cast<uint8_t>(FrameType::kStatus)), kStatusFrameSize);
  EXPECT_EQ(frame_size(0x00), 0u);
  EXPECT_EQ(frame_size(0xFF), 0u);
}

TEST(FrameCodec, SensorFrameGoldenBytes) {
  // Pins docs/protocol.md byte by byte; a layout change must change this test and the version.
  const std::vector<uint8_t> expected = {
      0x02, 0x11, 0x42,        // version, type, seq
      0x04, 0x03, 0x02, 0x01,  // t_ms
      0xD2, 0x04,              // v_left 1234 mm/s
      0x0C, 0xFE,              // v_right -500 mm/s
      0x2C, 0x01,              // ticks_left 300
      0xFE, 0xFF,              // ticks_right -2
      0x64, 0x00,              // yaw rate 100 mrad/s
      0x00, 0x40,              // yaw +pi/2
      0x00, 0xC0,              // compass yaw -pi/2
      0xFA, 0x00,              // sonar left 250 mm
      0xA0, 0x0F,              // sonar middle 4000 mm
      0x00, 0x00,              // sonar right 0 mm
      0x18, 0x35,              // status word 0x3518
      0x9E, 0xC6};             // CRC-16 (0xC107, init 0xFFFF) 0x9EC6, high byte first
  EXPECT_EQ(encode(sample_sensor()), expected);
}

TEST(FrameCodec, GpsAndStatusHeaderAndFieldOffsets) {
  const auto g = encode(sample_gps());
  EXPECT_EQ(g[0], kProtocolVersion);
  EXPECT_EQ(g[1], 0x12);
  EXPECT_EQ(g[2], 7);
  EXPECT_EQ(rover::util::get_i32(&g[7]), 503777990);
  EXPECT_EQ(rover::util::get_i32(&g[11]), -41268230);
  EXPECT_EQ(g[15], 1);
  EXPECT_EQ(g[16], 9);
  EXPECT_EQ(g[17], 9);  // hdop 0.9 in 0.1 steps
  EXPECT_EQ(rover::util::get_u16(&g[18]), 120);
  const auto s = encode(sample_status());
  EXPECT_EQ(s[1], 0x21);
  EXPECT_EQ(s[3], 0x41);                              // ack_seq
  EXPECT_EQ(rover::util::get_i16(&s[8]), 123);        // x cm
  EXPECT_EQ(rover::util::get_i16(&s[10]), -456);      // y cm
  EXPECT_EQ(s[18], 120);
  EXPECT_EQ(s[19], 255);
  EXPECT_EQ(s[20], 0x01 | (0x02 << 2));               // forward | backward << 2
  EXPECT_EQ(s[21], 0x01 | (2 << 1) | 0x08);           // line | ekf << 1 | failsafe
  EXPECT_EQ(s[22], 5);
  EXPECT_EQ(rover::util::get_i16(&s[23]), 400);
  EXPECT_EQ(rover::util::get_i16(&s[25]), -150);
}

TEST(FrameCodec, SensorRoundTripWithinResolution) {
  const SensorFrame in = sample_sensor();
  const auto b = encode(in);
  SensorFrame out;
  ASSERT_EQ(decode_sensor_frame(b.data(), b.size(), &out), DecodeStatus::kOk);
  EXPECT_EQ(out.seq, in.seq);
  EXPECT_EQ(out.t_ms, in.t_ms);
  EXPECT_NEAR(out.v_left_m_s, in.v_left_m_s, 0.0005f);
  EXPECT_NEAR(out.v_right_m_s, in.v_right_m_s, 0.0005f);
  EXPECT_EQ(out.ticks_left, in.ticks_left);
  EXPECT_EQ(out.ticks_right, in.ticks_right);
  EXPECT_NEAR(out.yaw_rate_rad_s, in.yaw_rate_rad_s, 0.0005f);
  EXPECT_NEAR(out.yaw_rad, in.yaw_rad, kAngleLsb);
  EXPECT_NEAR(out.compass_yaw_rad, in.compass_yaw_rad, kAngleLsb);
  EXPECT_EQ(out.compass_valid, true);
  EXPECT_EQ(out.gyro_valid, true);
  EXPECT_NEAR(out.sonar_left_m, 0.25f, 1e-6f);
  EXPECT_NEAR(out.sonar_middle_m, 4.0f, 1e-6f);
  EXPECT_EQ(out.sonar_right_m, 0.0f);
  EXPECT_EQ(out.sonar_left_status, SonarStatus::kOk);
  EXPECT_EQ(out.sonar_middle_status, SonarStatus::kTooFar);
  EXPECT_EQ(out.sonar_right_status, SonarStatus::kTimeout);
  EXPECT_EQ(out.line_code, 2);
}

TEST(FrameCodec, SensorExtremeValuesSaturate) {
  SensorFrame in;
  in.seq = 255;
  in.t_ms = 0xFFFFFFFFu;
  in.v_left_m_s = 1000.0f;   // beyond +32.767 m/s
  in.v_right_m_s = -1000.0f;
  in.ticks_left = INT16_MIN;
  in.ticks_right = INT16_MAX;
  in.yaw_rate_rad_s = std::numeric_limits<float>::infinity();
  in.yaw_rad = std::numeric_limits<float>::quiet_NaN();
  in.compass_yaw_rad = -kPi;  // the same direction as +pi
  in.sonar_left_m = 1e6f;
  in.sonar_middle_m = -3.0f;
  in.sonar_right_m = std::numeric_limits<float>::quiet_NaN();
  in.sonar_left_status = SonarStatus::kTimeout;
  in.sonar_middle_status = SonarStatus::kTimeout;
  in.sonar_right_status = SonarStatus::kTimeout;
  in.line_code = 7;
  const auto b = encode(in);
  SensorFrame out;
  ASSERT_EQ(decode_sensor_frame(b.data(), b.size(), &out), DecodeStatus::kOk);
  EXPECT_EQ(out.seq, 255);
  EXPECT_EQ(out.t_ms, 0xFFFFFFFFu);
  EXPECT_FLOAT_EQ(out.v_left_m_s, 32.767f);
  EXPECT_FLOAT_EQ(out.v_right_m_s, -32.768f);
  EXPECT_EQ(out.ticks_left, INT16_MIN);
  EXPECT_EQ(out.ticks_right, INT16_MAX);
  EXPECT_FLOAT_EQ(out.yaw_rate_rad_s, 32.767f);
  EXPECT_EQ(out.yaw_rad, 0.0f);                 // NaN is sent as 0
  EXPECT_FLOAT_EQ(out.compass_yaw_rad, kPi);    // (-pi, pi]: -pi comes back as +pi
  EXPECT_FLOAT_EQ(out.sonar_left_m, 65.535f);
  EXPECT_EQ(out.sonar_middle_m, 0.0f);
  EXPECT_EQ(out.sonar_right_m, 0.0f);
  EXPECT_EQ(out.line_code, 7);
  EXPECT_FALSE(out.compass_valid);
  EXPECT_FALSE(out.gyro_valid);
}

TEST(FrameCodec, AngleEncodingWrapsAndStaysHalfOpen) {
  EXPECT_EQ(encode_angle(0.0f), 0);
  EXPECT_EQ(encode_angle(kPi), INT16_MIN);
  EXPECT_EQ(encode_angle(-kPi), INT16_MIN);
  EXPECT_EQ(encode_angle(kPi / 2.0f), 16384);
  EXPECT_EQ(encode_angle(3.0f * kPi / 2.0f), -16384);   // wraps to -pi/2
  EXPECT_EQ(encode_angle(-5.0f * kPi / 2.0f), -16384);
  EXPECT_FLOAT_EQ(decode_angle(INT16_MIN), kPi);
  EXPECT_GT(decode_angle(INT16_MIN + 1), -kPi);
  EXPECT_LT(decode_angle(INT16_MAX), kPi);
  // Every code survives decode -> encode exactly.
  for (int32_t raw = INT16_MIN; raw <= INT16_MAX; ++raw) {
    ASSERT_EQ(encode_angle(decode_angle(static_cast<int16_t>(raw))), raw) << raw;
  }
}

TEST(FrameCodec, GpsRoundTripKeepsFullPrecision) {
  GpsFrame in = sample_gps();
  in.lat_e7 = -900000000;
  in.lon_e7 = 1800000000;
  in.age_ms = 65535;
  const auto b = encode(in);
  GpsFrame out;
  ASSERT_EQ(decode_gps_frame(b.data(), b.size(), &out), DecodeStatus::kOk);
  EXPECT_EQ(out.lat_e7, -900000000);
  EXPECT_EQ(out.lon_e7, 1800000000);
  EXPECT_EQ(out.quality, 1);
  EXPECT_EQ(out.satellites, 9);
  EXPECT_NEAR(out.hdop, 0.9f, 1e-6f);
  EXPECT_EQ(out.age_ms, 65535);
  EXPECT_EQ(out.t_ms, 123456u);
}

TEST(FrameCodec, GpsHdopUnknownAndSaturation) {
  GpsFrame in = sample_gps();
  in.hdop = std::numeric_limits<float>::quiet_NaN();
  auto b = encode(in);
  EXPECT_EQ(b[17], 0xFF);
  GpsFrame out;
  ASSERT_EQ(decode_gps_frame(b.data(), b.size(), &out), DecodeStatus::kOk);
  EXPECT_TRUE(std::isnan(out.hdop));
  in.hdop = 99.0f;
  b = encode(in);
  ASSERT_EQ(decode_gps_frame(b.data(), b.size(), &out), DecodeStatus::kOk);
  EXPECT_FLOAT_EQ(out.hdop, 25.4f);  // never the "unknown" code
  in.hdop = -1.0f;
  b = encode(in);
  ASSERT_EQ(decode_gps_frame(b.data(), b.size(), &out), DecodeStatus::kOk);
  EXPECT_EQ(out.hdop, 0.0f);
}

TEST(FrameCodec, StatusRoundTripAndExtremes) {
  StatusFrame in = sample_status();
  auto b = encode(in);
  StatusFrame out;
  ASSERT_EQ(decode_status_frame(b.data(), b.size(), &out), DecodeStatus::kOk);
  EXPECT_EQ(out.seq, 200);
  EXPECT_EQ(out.ack_seq, 0x41);
  EXPECT_EQ(out.t_ms, 99999u);
  EXPECT_NEAR(out.x_m, 1.23f, 0.005f);
  EXPECT_NEAR(out.y_m, -4.56f, 0.005f);
  EXPECT_NEAR(out.yaw_rad, 0.75f, kAngleLsb);
  EXPECT_NEAR(out.v_cmd_m_s, 0.3f, 0.0005f);
  EXPECT_NEAR(out.yaw_rate_cmd_rad_s, -0.2f, 0.0005f);
  EXPECT_EQ(out.pwm_left, 120);
  EXPECT_EQ(out.pwm_right, 255);
  EXPECT_EQ(out.dir_left, MotorDirection::kForward);
  EXPECT_EQ(out.dir_right, MotorDirection::kBackward);
  EXPECT_EQ(out.mode, Mode::kLine);
  EXPECT_EQ(out.observer, ObserverKind::kEkf);
  EXPECT_TRUE(out.failsafe);
  EXPECT_EQ(out.guidance_state, 5);
  EXPECT_NEAR(out.target_x_m, 4.0f, 0.005f);
  EXPECT_NEAR(out.target_y_m, -1.5f, 0.005f);

  in.x_m = 1000.0f;   // beyond +-327.67 m
  in.y_m = -1000.0f;
  in.dir_left = MotorDirection::kBrake;
  in.dir_right = MotorDirection::kRelease;
  in.observer = ObserverKind::kLocator;
  in.mode = Mode::kTarget;
  in.failsafe = false;
  b = encode(in);
  ASSERT_EQ(decode_status_frame(b.data(), b.size(), &out), DecodeStatus::kOk);
  EXPECT_FLOAT_EQ(out.x_m, 327.67f);
  EXPECT_FLOAT_EQ(out.y_m, -327.68f);
  EXPECT_EQ(out.dir_left, MotorDirection::kBrake);
  EXPECT_EQ(out.dir_right, MotorDirection::kRelease);
  EXPECT_EQ(out.observer, ObserverKind::kLocator);
  EXPECT_EQ(out.mode, Mode::kTarget);
  EXPECT_FALSE(out.failsafe);
}

TEST(FrameCodec, DecodeThenEncodeIsIdentityOnRandomFrames) {
  // Decoded values are exact multiples of the resolution, so re-encoding reproduces the bytes.
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> speed(-40.0f, 40.0f), angle(-10.0f, 10.0f), range(-1.0f, 70.0f),
      pos(-400.0f, 400.0f), hdop(0.0f, 30.0f);
  for (int i = 0; i < 500; ++i) {
    SensorFrame s;
    s.seq = static_cast<uint8_t>(rng());
    s.t_ms = static_cast<uint32_t>(rng());
    s.v_left_m_s = speed(rng);
    s.v_right_m_s = speed(rng);
    s.ticks_left = static_cast<int16_t>(rng());
    s.ticks_right = static_cast<int16_t>(rng());
    s.yaw_rate_rad_s = speed(rng);
    s.yaw_rad = angle(rng);
    s.compass_yaw_rad = angle(rng);
    s.compass_valid = rng() & 1;
    s.gyro_valid = rng() & 1;
    s.sonar_left_m = range(rng);
    s.sonar_middle_m = range(rng);
    s.sonar_right_m = range(rng);
    s.sonar_left_status = static_cast<SonarStatus>(rng() % 5);
    s.sonar_middle_status = static_cast<SonarStatus>(rng() % 5);
    s.sonar_right_status = static_cast<SonarStatus>(rng() % 5);
    s.line_code = static_cast<uint8_t>(rng() % 8);
    const auto b = encode(s);
    SensorFrame d;
    ASSERT_EQ(decode_sensor_frame(b.data(), b.size(), &d), DecodeStatus::kOk);
    ASSERT_EQ(encode(d), b) << "sensor frame " << i;
    EXPECT_GT(d.yaw_rad, -kPi);
    EXPECT_LE(d.yaw_rad, kPi);

    GpsFrame g;
    g.seq = static_cast<uint8_t>(rng());
    g.t_ms = static_cast<uint32_t>(rng());
    g.lat_e7 = static_cast<int32_t>(rng());
    g.lon_e7 = static_cast<int32_t>(rng());
    g.quality = static_cast<uint8_t>(rng());
    g.satellites = static_cast<uint8_t>(rng());
    g.hdop = (i % 10 == 0) ? std::numeric_limits<float>::quiet_NaN() : hdop(rng);
    g.age_ms = static_cast<uint16_t>(rng());
    const auto gb = encode(g);
    GpsFrame gd;
    ASSERT_EQ(decode_gps_frame(gb.data(), gb.size(), &gd), DecodeStatus::kOk);
    ASSERT_EQ(encode(gd), gb) << "gps frame " << i;

    StatusFrame t;
    t.seq = static_cast<uint8_t>(rng());
    t.ack_seq = static_cast<uint8_t>(rng());
    t.t_ms = static_cast<uint32_t>(rng());
    t.x_m = pos(rng);
    t.y_m = pos(rng);
    t.yaw_rad = angle(rng);
    t.v_cmd_m_s = speed(rng);
    t.yaw_rate_cmd_rad_s = speed(rng);
    t.pwm_left = static_cast<uint8_t>(rng());
    t.pwm_right = static_cast<uint8_t>(rng());
    t.dir_left = static_cast<MotorDirection>(rng() % 4);
    t.dir_right = static_cast<MotorDirection>(rng() % 4);
    t.mode = static_cast<Mode>(rng() % 2);
    t.observer = static_cast<ObserverKind>(rng() % 4);
    t.failsafe = rng() & 1;
    t.guidance_state = static_cast<uint8_t>(rng());
    t.target_x_m = pos(rng);
    t.target_y_m = pos(rng);
    const auto tb = encode(t);
    StatusFrame td;
    ASSERT_EQ(decode_status_frame(tb.data(), tb.size(), &td), DecodeStatus::kOk);
    ASSERT_EQ(encode(td), tb) << "status frame " << i;
  }
}

TEST(FrameCodec, RejectsEverySingleBitFlip) {
  for (const auto& [type, good] : all_samples()) {
    ASSERT_EQ(decode_as(type, good), DecodeStatus::kOk);
    for (size_t bit = 0; bit < good.size() * 8; ++bit) {
      auto b = good;
      b[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
      EXPECT_EQ(decode_as(type, b), DecodeStatus::kBadCrc)
          << "type " << static_cast<int>(type) << " bit " << bit;
    }
  }
}

TEST(FrameCodec, RejectsEveryDoubleBitFlip) {
  // HD = 5 at these lengths (crc16.h): no pair of flipped bits gets through either.
  for (const auto& [type, good] : all_samples()) {
    const size_t nbits = good.size() * 8;
    for (size_t i = 0; i < nbits; ++i) {
      for (size_t j = i + 1; j < nbits; ++j) {
        auto b = good;
        b[i / 8] ^= static_cast<uint8_t>(1u << (i % 8));
        b[j / 8] ^= static_cast<uint8_t>(1u << (j % 8));
        ASSERT_NE(decode_as(type, b), DecodeStatus::kOk) << "bits " << i << ", " << j;
      }
    }
  }
}

TEST(FrameCodec, RejectsEveryTripleBitFlipOfTheLongestFrame) {
  // 2.5 million patterns in the 31-byte SensorFrame; the HD = 5 proof for 4-bit errors is in
  // test_crc16.cpp (syndromes), this runs the real decoder.
  const auto good = encode(sample_sensor());
  const size_t nbits = good.size() * 8;
  for (size_t i = 0; i < nbits; ++i) {
    for (size_t j = i + 1; j < nbits; ++j) {
      auto b = good;
      b[i / 8] ^= static_cast<uint8_t>(1u << (i % 8));
      b[j / 8] ^= static_cast<uint8_t>(1u << (j % 8));
      for (size_t k = j + 1; k < nbits; ++k) {
        b[k / 8] ^= static_cast<uint8_t>(1u << (k % 8));
        ASSERT_NE(check_frame(b.data(), b.size(), nullptr, nullptr), DecodeStatus::kOk)
            << "bits " << i << ", " << j << ", " << k;
        b[k / 8] ^= static_cast<uint8_t>(1u << (k % 8));
      }
    }
  }
}

TEST(FrameCodec, RejectsEverySingleByteError) {
  // Any damage confined to one byte is a burst of at most 8 bits (and two adjacent bytes one of at
  // most 16): always detected.
  for (const auto& [type, good] : all_samples()) {
    for (size_t byte = 0; byte < good.size(); ++byte) {
      for (unsigned mask = 1; mask < 256; ++mask) {
        auto b = good;
        b[byte] ^= static_cast<uint8_t>(mask);
        ASSERT_EQ(decode_as(type, b), DecodeStatus::kBadCrc) << "byte " << byte << " mask " << mask;
      }
    }
  }
}

TEST(FrameCodec, RandomMultiByteCorruptionIsAlmostNeverAccepted) {
  // The simulator's link fault (sim/link/link_channel.cpp): each byte is hit with probability p and
  // XORed with a uniform non-zero mask; a frame that came through unchanged is drawn again. 10^6
  // corrupted frames of random content, a third of each type. No 16-bit check can reject every
  // such pattern: the exact undetected fraction of the CRC alone (docs/protocol.md, from the dual
  // code's byte-weight distribution) is 6.9e-6 of corrupted SensorFrames at p = 5 %, 4.6e-6 of
  // GpsFrames, 6.5e-6 of StatusFrames, so ~6 CRC passes are expected here (fewer past the version,
  // type and value checks); CRC-8 would pass ~2000. The bound is ~4 sigma above the expectation
  // and fails for any check much weaker than 16 bits.
  std::mt19937_64 rng(20240605);
  std::uniform_int_distribution<int> mask(1, 255);
  std::bernoulli_distribution hit(0.05);
  const std::vector<std::pair<FrameType, std::vector<uint8_t>>> kinds = all_samples();
  constexpr int kTrials = 1000000;
  int crc_passed = 0;
  int accepted = 0;
  uint64_t bytes_hit = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const auto& [type, sample] = kinds[static_cast<size_t>(trial % 3)];
    auto good = sample;
    for (size_t i = kHeaderSize; i + kCrcSize < good.size(); ++i) good[i] = static_cast<uint8_t>(rng());
    resign(&good);  // random content, including undefined enum codes: only the CRC matters here
    auto bad = good;
    bool changed = false;
    while (!changed) {
      for (auto& byte : bad) {
        if (!hit(rng)) continue;
        byte ^= static_cast<uint8_t>(mask(rng));
        changed = true;
        ++bytes_hit;
      }
    }
    const size_t n = bad.size() - kCrcSize;
    crc_passed += rover::util::crc16(bad.data(), n) == ((bad[n] << 8) | bad[n + 1]) ? 1 : 0;
    accepted += decode_as(type, bad) == DecodeStatus::kOk ? 1 : 0;
  }
  std::printf("[          ] of %d corrupted frames (%.2f damaged bytes each): CRC passed %d, accepted %d\n",
              kTrials, static_cast<double>(bytes_hit) / kTrials, crc_passed, accepted);
  EXPECT_LE(crc_passed, 16);
  EXPECT_LE(accepted, crc_passed);
}

TEST(FrameCodec, RejectsWrongVersion) {
  for (const auto& [type, good] : all_samples()) {
    for (uint8_t v : {uint8_t{0}, uint8_t{kProtocolVersion + 1}, uint8_t{0xFF}}) {
      auto b = good;
      b[0] = v;
      resign(&b);
      EXPECT_EQ(decode_as(type, b), DecodeStatus::kBadVersion);
    }
  }
}

TEST(FrameCodec, RejectsUnknownAndUnexpectedType) {
  auto b = encode(sample_sensor());
  b[1] = 0x13;  // not a frame type
  resign(&b);
  EXPECT_EQ(decode_as(FrameType::kSensor, b), DecodeStatus::kBadType);
  EXPECT_EQ(check_frame(b.data(), b.size(), nullptr, nullptr), DecodeStatus::kBadType);
  // A valid frame handed to the wrong decoder.
  const auto s = encode(sample_status());
  EXPECT_EQ(decode_as(FrameType::kSensor, s), DecodeStatus::kBadType);
  EXPECT_EQ(decode_as(FrameType::kGps, s), DecodeStatus::kBadType);
  const auto g = encode(sample_gps());
  EXPECT_EQ(decode_as(FrameType::kStatus, g), DecodeStatus::kBadType);
}

TEST(FrameCodec, RejectsWrongLength) {
  for (const auto& [type, good] : all_samples()) {
    // Truncated and extended frames, with a CRC that matches their own bytes.
    auto shorter = good;
    shorter.pop_back();
    shorter.back() = 0;
    resign(&shorter);
    EXPECT_EQ(decode_as(type, shorter), DecodeStatus::kBadLength);
    auto longer = good;
    longer.push_back(0);
    resign(&longer);
    EXPECT_EQ(decode_as(type, longer), DecodeStatus::kBadLength);
    // Too short to hold a header and CRC at all.
    for (size_t n = 0; n < kHeaderSize + kCrcSize; ++n) {
      std::vector<uint8_t> tiny(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(n));
      EXPECT_EQ(check_frame(tiny.data(), tiny.size(), nullptr, nullptr), DecodeStatus::kBadLength);
    }
  }
  SensorFrame f;
  EXPECT_EQ(decode_sensor_frame(nullptr, kSensorFrameSize, &f), DecodeStatus::kBadLength);
}

TEST(FrameCodec, RejectsReservedBitsAndUndefinedEnums) {
  auto b = encode(sample_sensor());
  b[28] |= 0x40;  // status word bit 14 (reserved)
  resign(&b);
  EXPECT_EQ(decode_as(FrameType::kSensor, b), DecodeStatus::kBadValue);
  for (uint16_t code = 5; code <= 7; ++code) {
    for (int shift : {0, 3, 6}) {
      auto c = encode(sample_sensor());
      uint16_t word = rover::util::get_u16(&c[27]);
      word = static_cast<uint16_t>((word & ~(0x7u << shift)) | (code << shift));
      rover::util::put_u16(&c[27], word);
      resign(&c);
      EXPECT_EQ(decode_as(FrameType::kSensor, c), DecodeStatus::kBadValue) << code << " at " << shift;
    }
  }
  auto s = encode(sample_status());
  s[20] |= 0x10;  // drive reserved
  resign(&s);
  EXPECT_EQ(decode_as(FrameType::kStatus, s), DecodeStatus::kBadValue);
  s = encode(sample_status());
  s[21] |= 0x80;  // mode reserved
  resign(&s);
  EXPECT_EQ(decode_as(FrameType::kStatus, s), DecodeStatus::kBadValue);
}

TEST(FrameCodec, RejectsAllZeroAndIdleBus) {
  for (size_t n : {kSensorFrameSize, kGpsFrameSize, kStatusFrameSize}) {
    std::vector<uint8_t> zeros(n, 0x00), ones(n, 0xFF);
    EXPECT_NE(check_frame(zeros.data(), n, nullptr, nullptr), DecodeStatus::kOk);
    EXPECT_NE(check_frame(ones.data(), n, nullptr, nullptr), DecodeStatus::kOk);
  }
}

TEST(FrameCodec, DecodeLeavesOutputUntouchedOnReject) {
  auto b = encode(sample_sensor());
  b[5] ^= 0x01;
  SensorFrame out;
  out.t_ms = 77;
  EXPECT_EQ(decode_sensor_frame(b.data(), b.size(), &out), DecodeStatus::kBadCrc);
  EXPECT_EQ(out.t_ms, 77u);
}

TEST(FrameCodec, CheckFrameReportsTypeAndSeq) {
  for (const auto& [type, b] : all_samples()) {
    FrameType t = FrameType::kSensor;
    uint8_t seq = 0;
    ASSERT_EQ(check_frame(b.data(), b.size(), &t, &seq), DecodeStatus::kOk);
    EXPECT_EQ(t, type);
    EXPECT_EQ(seq, b[2]);
  }
}

TEST(FrameCodec, EncodeRefusesSmallBufferWithoutWriting) {
  const std::vector<uint8_t> fresh(40, 0xEE);
  auto buf = fresh;
  EXPECT_EQ(encode_sensor_frame(sample_sensor(), buf.data(), kSensorFrameSize - 1), 0u);
  EXPECT_EQ(encode_gps_frame(sample_gps(), buf.data(), kGpsFrameSize - 1), 0u);
  EXPECT_EQ(encode_status_frame(sample_status(), buf.data(), kStatusFrameSize - 1), 0u);
  EXPECT_EQ(encode_gps_frame(sample_gps(), nullptr, 100), 0u);
  EXPECT_EQ(buf, fresh);
  // Larger buffers are fine; only the frame's bytes are written.
  EXPECT_EQ(encode_status_frame(sample_status(), buf.data(), buf.size()), kStatusFrameSize);
  EXPECT_EQ(buf[kStatusFrameSize], 0xEE);
}

TEST(FrameCodec, EncodeRefusesUndefinedEnumValues) {
  uint8_t buf[kMaxFrameSize];
  SensorFrame s = sample_sensor();
  s.sonar_middle_status = static_cast<SonarStatus>(5);
  EXPECT_EQ(encode_sensor_frame(s, buf, sizeof buf), 0u);
  s = sample_sensor();
  s.line_code = 8;
  EXPECT_EQ(encode_sensor_frame(s, buf, sizeof buf), 0u);
  StatusFrame t = sample_status();
  t.mode = static_cast<Mode>(2);
  EXPECT_EQ(encode_status_frame(t, buf, sizeof buf), 0u);
  t = sample_status();
  t.observer = static_cast<ObserverKind>(4);
  EXPECT_EQ(encode_status_frame(t, buf, sizeof buf), 0u);
  t = sample_status();
  t.dir_right = static_cast<MotorDirection>(4);
  EXPECT_EQ(encode_status_frame(t, buf, sizeof buf), 0u);
}

TEST(FrameCodec, TickDeltaAcrossWrap) {
  EXPECT_EQ(tick_delta(5, 3), 2);
  EXPECT_EQ(tick_delta(-32768, 32767), 1);    // +1 across the wrap
  EXPECT_EQ(tick_delta(32767, -32768), -1);   // reversing back across it
  EXPECT_EQ(tick_delta(-5, 10), -15);
}

TEST(FrameCodec, StatusNamesAreDistinct) {
  std::vector<std::string> names;
  for (uint8_t i = 0; i < kDecodeStatusCount; ++i) {
    names.emplace_back(decode_status_name(static_cast<DecodeStatus>(i)));
    EXPECT_NE(names.back(), "unknown");
    for (size_t j = 0; j + 1 < names.size(); ++j) EXPECT_NE(names[j], names.back());
  }
  EXPECT_STREQ(decode_status_name(DecodeStatus::kBadCrc), "bad_crc");
}
