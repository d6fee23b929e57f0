// SPDX-License-Identifier: MIT
// libFuzzer target for the board-to-board link (frame_codec, uart_framer, link_monitor) and, as
// the other parser of untrusted bytes in the same family, the CSV log row parser. Each input is
// used three ways; any broken invariant aborts (reported as a crash):
//  1. as one received frame: decoding never reads past len, and a frame that decodes re-encodes
//     to exactly the same bytes (the codec has one canonical encoding per value);
//  2. as a UART byte stream: packets never exceed the deframer buffer, and every packet that
//     decodes survives re-framing unchanged;
//  3. as a log row: a row that parses re-formats, and that text parses and formats to itself;
//  4. as field values (structure-aware, so it needs no seed corpus): a frame built from them
//     encodes, decodes to the same bytes, and every corruption of 1 to 4 bits of it is rejected
//     (CRC-16 HD = 5 up to 32-byte frames, crc16.h); a log record built from them formats within
//     kMaxRowChars, parses, and formats to the same text.
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <vector>

#include "rover/link/frame_codec.h"
#include "rover/link/link_monitor.h"
#include "rover/link/uart_framer.h"
#include "rover/log/log_record.h"
#include "rover/util/byte_codec.h"

using namespace rover::link;

namespace {

#define FUZZ_CHECK(cond)                                                    \
  do {                                                                      \
    if (!(cond)) {                                                          \
      fprintf(stderr, "invariant failed: %s (line %d)\n", #cond, __LINE__); \
      abort();                                                              \
    }                                                                       \
  } while (0)

// Decode with every decoder; returns the status of the one matching the type byte (or the first).
DecodeStatus check_one_frame(const uint8_t* data, size_t size, LinkMonitor* monitor) {
  // Copy into an exactly sized heap buffer so ASan catches any read past the end.
  std::vector<uint8_t> buf(data, data + size);
  const uint8_t* p = buf.empty() ? nullptr : buf.data();

  FrameType type = FrameType::kSensor;
  uint8_t seq = 0;
  const DecodeStatus st = check_frame(p, size, &type, &seq);
  monitor->record(st, seq);

  uint8_t out[kMaxFrameSize];
  SensorFrame s;
  const DecodeStatus ss = decode_sensor_frame(p, size, &s);
  if (ss == DecodeStatus::kOk) {
    FUZZ_CHECK(st == DecodeStatus::kOk && type == FrameType::kSensor);
    FUZZ_CHECK(encode_sensor_frame(s, out, sizeof out) == size && memcmp(out, p, size) == 0);
    FUZZ_CHECK(s.yaw_rad > -3.1416f && s.yaw_rad <= 3.1416f);
    FUZZ_CHECK(s.line_code <= 7);
  }
  GpsFrame g;
  const DecodeStatus gs = decode_gps_frame(p, size, &g);
  if (gs == DecodeStatus::kOk) {
    FUZZ_CHECK(st == DecodeStatus::kOk && type == FrameType::kGps);
    FUZZ_CHECK(encode_gps_frame(g, out, sizeof out) == size && memcmp(out, p, size) == 0);
  }
  StatusFrame t;
  const DecodeStatus ts = decode_status_frame(p, size, &t);
  if (ts == DecodeStatus::kOk) {
    FUZZ_CHECK(st == DecodeStatus::kOk && type == FrameType::kStatus);
    FUZZ_CHECK(encode_status_frame(t, out, sizeof out) == size && memcmp(out, p, size) == 0);
  }
  // At most one decoder accepts a given buffer, and check_frame agrees with it on the CRC verdict.
  const int accepted = (ss == DecodeStatus::kOk) + (gs == DecodeStatus::kOk) + (ts == DecodeStatus::kOk);
  FUZZ_CHECK(accepted <= 1);
  if (st == DecodeStatus::kBadCrc) FUZZ_CHECK(ss == DecodeStatus::kBadCrc && gs == DecodeStatus::kBadCrc);
  FUZZ_CHECK(static_cast<uint8_t>(st) < kDecodeStatusCount);
  return st;
}

void check_stream(const uint8_t* data, size_t size, LinkMonitor* monitor) {
  UartDeframer d;
  uint32_t packets = 0;
  for (size_t i = 0; i < size; ++i) {
    if (!d.push(data[i])) continue;
    ++packets;
    FUZZ_CHECK(d.packet_size() <= kUartMaxPacketSize);
    std::vector<uint8_t> packet(d.packet(), d.packet() + d.packet_size());
    if (check_one_frame(packet.data(), packet.size(), monitor) != DecodeStatus::kOk) continue;
    uint8_t wire[kUartMaxEncodedSize];
    const size_t n = uart_encode_frame(packet.data(), packet.size(), wire, sizeof wire);
    FUZZ_CHECK(n > 0 && n <= kUartMaxEncodedSize);
    UartDeframer again;
    bool done = false;
    for (size_t k = 0; k < n; ++k) {
      if (again.push(wire[k])) {
        FUZZ_CHECK(!done);
        done = true;
        FUZZ_CHECK(again.packet_size() == packet.size());
        FUZZ_CHECK(memcmp(again.packet(), packet.data(), packet.size()) == 0);
      }
    }
    FUZZ_CHECK(done);
  }
  FUZZ_CHECK(d.counters().packets == packets);
}

void check_log_row(const uint8_t* data, size_t size) {
  namespace lg = rover::log;
  std::vector<char> text(data, data + size);
  lg::LogRecord r;
  uint8_t col = 0;
  const lg::ParseStatus st = lg::parse_row(text.empty() ? nullptr : text.data(), size, &r, &col);
  if (st != lg::ParseStatus::kOk) {
    FUZZ_CHECK(st == lg::ParseStatus::kEmpty || col <= lg::kColumnCount);
    return;
  }
  char first[lg::kMaxRowChars + 1];
  const size_t n1 = lg::format_row(r, first, sizeof first);
  FUZZ_CHECK(n1 > 0 && n1 <= lg::kMaxRowChars);
  lg::LogRecord r2;
  FUZZ_CHECK(lg::parse_row(first, n1, &r2, nullptr) == lg::ParseStatus::kOk);
  char second[lg::kMaxRowChars + 1];
  const size_t n2 = lg::format_row(r2, second, sizeof second);
  FUZZ_CHECK(n2 == n1 && memcmp(first, second, n1) == 0);
}

// Any float bit pattern (NaN, inf, huge) is fair input to an encoder.
float any_float(rover::util::ByteReader* r) { return r->f32(); }

template <typename Frame>
void check_built_frame(const Frame& f, size_t (*encode)(const Frame&, uint8_t*, size_t),
                       DecodeStatus (*decode)(const uint8_t*, size_t, Frame*), const uint16_t* flips) {
  uint8_t buf[kMaxFrameSize];
  const size_t n = encode(f, buf, sizeof buf);
  FUZZ_CHECK(n > 0);
  Frame d;
  FUZZ_CHECK(decode(buf, n, &d) == DecodeStatus::kOk);
  uint8_t again[kMaxFrameSize];
  FUZZ_CHECK(encode(d, again, sizeof again) == n && memcmp(again, buf, n) == 0);
  // Flip up to four bits one after another (a repeated position flips back); after each, the
  // frame differs from the valid one in 0..4 bits and must be rejected unless it is unchanged.
  const size_t bits = n * 8;
  for (int k = 0; k < 4; ++k) {
    const size_t pos = flips[k] % bits;
    buf[pos / 8] = static_cast<uint8_t>(buf[pos / 8] ^ (1u << (pos % 8)));
    int weight = 0;
    for (size_t i = 0; i < n; ++i) weight += __builtin_popcount(static_cast<unsigned>(buf[i] ^ again[i]));
    const DecodeStatus st = decode(buf, n, &d);
    if (weight == 0) FUZZ_CHECK(st == DecodeStatus::kOk);
    if (weight == 1) FUZZ_CHECK(st == DecodeStatus::kBadCrc);
    if (weight > 1) FUZZ_CHECK(st != DecodeStatus::kOk);
  }
}

void check_structured(const uint8_t* data, size_t size) {
  if (size < 1) return;
  rover::util::ByteReader r(data + 1, size - 1);
  uint16_t flips[4];
  for (uint16_t& f : flips) f = r.u16();
  switch (data[0] % 4) {
    case 0: {
      SensorFrame f;
      f.seq = r.u8();
      f.t_ms = r.u32();
      f.v_left_m_s = any_float(&r);
      f.v_right_m_s = any_float(&r);
      f.ticks_left = r.i16();
      f.ticks_right = r.i16();
      f.yaw_rate_rad_s = any_float(&r);
      f.yaw_rad = any_float(&r);
      f.compass_yaw_rad = any_float(&r);
      const uint8_t flags = r.u8();
      f.compass_valid = (flags & 1u) != 0;
      f.gyro_valid = (flags & 2u) != 0;
      f.line_code = static_cast<uint8_t>((flags >> 2) & 7u);
      f.sonar_left_m = any_float(&r);
      f.sonar_middle_m = any_float(&r);
      f.sonar_right_m = any_float(&r);
      f.sonar_left_status = static_cast<SonarStatus>(r.u8() % 5);
      f.sonar_middle_status = static_cast<SonarStatus>(r.u8() % 5);
      f.sonar_right_status = static_cast<SonarStatus>(r.u8() % 5);
      check_built_frame(f, encode_sensor_frame, decode_sensor_frame, flips);
      break;
    }
    case 1: {
      GpsFrame f;
      f.seq = r.u8();
      f.t_ms = r.u32();
      f.lat_e7 = r.i32();
      f.lon_e7 = r.i32();
      f.quality = r.u8();
      f.satellites = r.u8();
      f.hdop = any_float(&r);
      f.age_ms = r.u16();
      check_built_frame(f, encode_gps_frame, decode_gps_frame, flips);
      break;
    }
    case 2: {
      StatusFrame f;
      f.seq = r.u8();
      f.ack_seq = r.u8();
      f.t_ms = r.u32();
      f.x_m = any_float(&r);
      f.y_m = any_float(&r);
      f.yaw_rad = any_float(&r);
      f.v_cmd_m_s = any_float(&r);
      f.yaw_rate_cmd_rad_s = any_float(&r);
      f.pwm_left = r.u8();
      f.pwm_right = r.u8();
      const uint8_t bits = r.u8();
      f.dir_left = static_cast<MotorDirection>(bits & 3u);
      f.dir_right = static_cast<MotorDirection>((bits >> 2) & 3u);
      f.mode = static_cast<Mode>((bits >> 4) & 1u);
      f.observer = static_cast<ObserverKind>((bits >> 5) & 3u);
      f.failsafe = (bits & 0x80u) != 0;
      f.guidance_state = r.u8();
      f.target_x_m = any_float(&r);
      f.target_y_m = any_float(&r);
      check_built_frame(f, encode_status_frame, decode_status_frame, flips);
      break;
    }
    default: {
      namespace lg = rover::log;
      lg::LogRecord rec;
      rec.t_ms = r.u32();
      rec.v_left_m_s = any_float(&r);
      rec.v_right_m_s = any_float(&r);
      rec.ticks_left = r.i32();
      rec.ticks_right = r.i32();
      rec.yaw_rate_rad_s = any_float(&r);
      rec.yaw_rad = any_float(&r);
      rec.compass_yaw_rad = any_float(&r);
      rec.sonar_left_m = any_float(&r);
      rec.sonar_middle_m = any_float(&r);
      rec.sonar_right_m = any_float(&r);
      rec.sonar_middle_status = static_cast<uint8_t>(r.u8() & 7u);
      rec.line_code = static_cast<uint8_t>(r.u8() & 7u);
      rec.gps_lat_e7 = r.i32();
      rec.gps_lon_e7 = r.i32();
      rec.gps_hdop = any_float(&r);
      rec.gps_age_ms = r.u32();
      rec.est_x_m = any_float(&r);
      rec.est_y_m = any_float(&r);
      rec.est_yaw_rad = any_float(&r);
      rec.cmd_v_m_s = any_float(&r);
      rec.cmd_yaw_rate_rad_s = any_float(&r);
      rec.pwm_left = r.u8();
      rec.dir_left = static_cast<uint8_t>(r.u8() & 3u);
      rec.guidance_state = r.u8();
      rec.target_x_m = any_float(&r);
      rec.target_y_m = any_float(&r);
      rec.link_lost = r.u32();
      rec.link_rejected = r.u32();
      char first[lg::kMaxRowChars + 1];
      const size_t n1 = lg::format_row(rec, first, sizeof first);
      FUZZ_CHECK(n1 > 0 && n1 <= lg::kMaxRowChars);
      lg::LogRecord back;
      uint8_t col = 0;
      const lg::ParseStatus st = lg::parse_row(first, n1, &back, &col);
      if (st != lg::ParseStatus::kOk) fprintf(stderr, "column %u of: %s", col, first);
      FUZZ_CHECK(st == lg::ParseStatus::kOk);
      char second[lg::kMaxRowChars + 1];
      const size_t n2 = lg::format_row(back, second, sizeof second);
      FUZZ_CHECK(n2 == n1 && memcmp(first, second, n1) == 0);
      break;
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  LinkMonitor monitor;
  check_one_frame(data, size, &monitor);
  check_stream(data, size, &monitor);
  check_log_row(data, size);
  check_structured(data, size);
  const LinkCounters& c = monitor.counters();
  FUZZ_CHECK(c.ok + c.rejected() >= 1);
  return 0;
}
