// SPDX-License-Identifier: MIT
#include "rover/link/frame_codec.h"

#include <math.h>

#include "rover/util/byte_codec.h"
#include "rover/util/crc16.h"
#include "rover/util/quantize.h"

namespace rover {
namespace link {
namespace {

using util::ByteReader;
using util::ByteWriter;

constexpr float kPiF = 3.14159265358979f;
constexpr float kLsbPerRad = 32768.0f / kPiF;
constexpr float kRadPerLsb = kPiF / 32768.0f;
constexpr float kMilliPerUnit = 1000.0f;  // m -> mm, rad -> mrad
constexpr float kUnitPerMilli = 0.001f;
constexpr float kCentiPerUnit = 100.0f;   // m -> cm
constexpr float kUnitPerCenti = 0.01f;
constexpr float kHdopLsbPerUnit = 10.0f;  // 0.1 per LSB
constexpr uint8_t kHdopUnknown = 0xFFu;
constexpr uint8_t kHdopMaxRaw = 254u;

// SensorFrame status word (offset 27).
constexpr uint16_t kSonarStatusMask = 0x7u;
constexpr uint8_t kSonarLeftShift = 0;
constexpr uint8_t kSonarMiddleShift = 3;
constexpr uint8_t kSonarRightShift = 6;
constexpr uint8_t kLineShift = 9;
constexpr uint16_t kLineMask = 0x7u;
constexpr uint16_t kCompassValidBit = 1u << 12;
constexpr uint16_t kGyroValidBit = 1u << 13;
constexpr uint16_t kSensorReservedBits = 0xC000u;
constexpr uint8_t kSonarStatusMax = static_cast<uint8_t>(SonarStatus::kTimeout);

// StatusFrame drive byte (offset 20) and mode byte (offset 21).
constexpr uint8_t kDirMask = 0x3u;
constexpr uint8_t kDirRightShift = 2;
constexpr uint8_t kDriveReservedBits = 0xF0u;
constexpr uint8_t kModeBit = 0x01u;
constexpr uint8_t kObserverShift = 1;
constexpr uint8_t kObserverMask = 0x3u;
constexpr uint8_t kFailsafeBit = 0x08u;
constexpr uint8_t kModeReservedBits = 0xF0u;

// Payload sizes pinned against the documented layout (docs/protocol.md): header + fields + CRC.
static_assert(kHeaderSize + 4 + 2 * 2 + 2 * 2 + 2 + 2 + 2 + 3 * 2 + 2 + kCrcSize == kSensorFrameSize,
              "SensorFrame layout");
static_assert(kHeaderSize + 4 + 4 + 4 + 1 + 1 + 1 + 2 + kCrcSize == kGpsFrameSize, "GpsFrame layout");
static_assert(kHeaderSize + 1 + 4 + 2 * 3 + 2 * 2 + 2 + 1 + 1 + 1 + 2 * 2 + kCrcSize == kStatusFrameSize,
              "StatusFrame layout");

int16_t milli_i16(float v) { return util::quantize_i16(v, kMilliPerUnit); }
float from_milli(int32_t raw) { return static_cast<float>(raw) * kUnitPerMilli; }
int16_t centi_i16(float v) { return util::quantize_i16(v, kCentiPerUnit); }
float from_centi(int16_t raw) { return static_cast<float>(raw) * kUnitPerCenti; }

bool valid_sonar(SonarStatus s) { return static_cast<uint8_t>(s) <= kSonarStatusMax; }

void write_header(ByteWriter* w, FrameType type, uint8_t seq) {
  w->u8(kProtocolVersion);
  w->u8(static_cast<uint8_t>(type));
  w->u8(seq);
}

static_assert(kCrcSize == 2, "the CRC is a 16-bit value");
static_assert(kMaxFrameSizeHd5 == util::kCrc16MaxCodewordHd5, "HD limit of the CRC in use");

// The CRC is the one big-endian field: sent high byte first, the frame reads as one polynomial
// (MSB-first CRC convention), so an error burst across the payload/CRC boundary is still a burst.
uint16_t stored_crc(const uint8_t* buf, size_t len) {
  return static_cast<uint16_t>((static_cast<uint16_t>(buf[len - 2]) << 8) | buf[len - 1]);
}

// Appends the CRC of everything written so far; returns the frame size, 0 if it did not fit.
size_t finish(ByteWriter* w, uint8_t* buf, size_t expected) {
  if (!w->ok() || w->size() + kCrcSize != expected) return 0;
  const uint16_t crc = util::crc16(buf, expected - kCrcSize);
  w->u8(static_cast<uint8_t>(crc >> 8));
  w->u8(static_cast<uint8_t>(crc & 0xFFu));
  return w->ok() ? expected : 0;
}

DecodeStatus check_expected(const uint8_t* buf, size_t len, FrameType expected) {
  FrameType type;
  const DecodeStatus st = check_frame(buf, len, &type, nullptr);
  if (st != DecodeStatus::kOk) return st;
  return type == expected ? DecodeStatus::kOk : DecodeStatus::kBadType;
}

}  // namespace

const char* decode_status_name(DecodeStatus status) {
  switch (status) {
    case DecodeStatus::kOk: return "ok";
    case DecodeStatus::kBadLength: return "bad_length";
    case DecodeStatus::kBadCrc: return "bad_crc";
    case DecodeStatus::kBadVersion: return "bad_version";
    case DecodeStatus::kBadType: return "bad_type";
    case DecodeStatus::kBadValue: return "bad_value";
  }
  return "unknown";
}

size_t frame_size(uint8_t type) {
  switch (type) {
    case static_cast<uint8_t>(FrameType::kSensor): return kSensorFrameSize;
    case static_cast<uint8_t>(FrameType::kGps): return kGpsFrameSize;
    case static_cast<uint8_t>(FrameType::kStatus): return kStatusFrameSize;
    default: return 0;
  }
}

int16_t encode_angle(float yaw_rad) {
  // Two's-complement wrap of the scaled angle is the wrap to [-pi, pi): the low 16 bits.
  const int32_t raw = util::round_to_i32(yaw_rad * kLsbPerRad);
  return static_cast<int16_t>(static_cast<uint16_t>(static_cast<uint32_t>(raw) & 0xFFFFu));
}

float decode_angle(int16_t raw) {
  if (raw == INT16_MIN) return kPiF;  // keep the documented half-open interval (-pi, pi]
  return static_cast<float>(raw) * kRadPerLsb;
}

size_t encode_sensor_frame(const SensorFrame& f, uint8_t* buf, size_t capacity) {
  if (!valid_sonar(f.sonar_left_status) || !valid_sonar(f.sonar_middle_status) ||
      !valid_sonar(f.sonar_right_status) || f.line_code > kLineMask || buf == nullptr ||
      capacity < kSensorFrameSize) {
    return 0;
  }
  ByteWriter w(buf, capacity);
  write_header(&w, FrameType::kSensor, f.seq);
  w.u32(f.t_ms);
  w.i16(milli_i16(f.v_left_m_s));
  w.i16(milli_i16(f.v_right_m_s));
  w.i16(f.ticks_left);
  w.i16(f.ticks_right);
  w.i16(milli_i16(f.yaw_rate_rad_s));
  w.i16(encode_angle(f.yaw_rad));
  w.i16(encode_angle(f.compass_yaw_rad));
  w.u16(util::quantize_u16(f.sonar_left_m, kMilliPerUnit));
  w.u16(util::quantize_u16(f.sonar_middle_m, kMilliPerUnit));
  w.u16(util::quantize_u16(f.sonar_right_m, kMilliPerUnit));
  uint16_t word = 0;
  word = static_cast<uint16_t>(word | (static_cast<uint16_t>(f.sonar_left_status) << kSonarLeftShift));
  word = static_cast<uint16_t>(word | (static_cast<uint16_t>(f.sonar_middle_status) << kSonarMiddleShift));
  word = static_cast<uint16_t>(word | (static_cast<uint16_t>(f.sonar_right_status) << kSonarRightShift));
  word = static_cast<uint16_t>(word | (static_cast<uint16_t>(f.line_code) << kLineShift));
  if (f.compass_valid) word = static_cast<uint16_t>(word | kCompassValidBit);
  if (f.gyro_valid) word = static_cast<uint16_t>(word | kGyroValidBit);
  w.u16(word);
  return finish(&w, buf, kSensorFrameSize);
}

size_t encode_gps_frame(const GpsFrame& f, uint8_t* buf, size_t capacity) {
  if (buf == nullptr || capacity < kGpsFrameSize) return 0;
  ByteWriter w(buf, capacity);
  write_header(&w, FrameType::kGps, f.seq);
  w.u32(f.t_ms);
  w.i32(f.lat_e7);
  w.i32(f.lon_e7);
  w.u8(f.quality);
  w.u8(f.satellites);
  w.u8(f.hdop != f.hdop ? kHdopUnknown
                        : static_cast<uint8_t>(util::quantize(f.hdop, kHdopLsbPerUnit, 0, kHdopMaxRaw)));
  w.u16(f.age_ms);
  return finish(&w, buf, kGpsFrameSize);
}

size_t encode_status_frame(const StatusFrame& f, uint8_t* buf, size_t capacity) {
  if (static_cast<uint8_t>(f.dir_left) > kDirMask || static_cast<uint8_t>(f.dir_right) > kDirMask ||
      static_cast<uint8_t>(f.mode) > kModeBit || static_cast<uint8_t>(f.observer) > kObserverMask ||
      buf == nullptr || capacity < kStatusFrameSize) {
    return 0;
  }
  ByteWriter w(buf, capacity);
  write_header(&w, FrameType::kStatus, f.seq);
  w.u8(f.ack_seq);
  w.u32(f.t_ms);
  w.i16(centi_i16(f.x_m));
  w.i16(centi_i16(f.y_m));
  w.i16(encode_angle(f.yaw_rad));
  w.i16(milli_i16(f.v_cmd_m_s));
  w.i16(milli_i16(f.yaw_rate_cmd_rad_s));
  w.u8(f.pwm_left);
  w.u8(f.pwm_right);
  w.u8(static_cast<uint8_t>(static_cast<uint8_t>(f.dir_left) |
                            (static_cast<uint8_t>(f.dir_right) << kDirRightShift)));
  uint8_t mode = static_cast<uint8_t>(f.mode);
  mode = static_cast<uint8_t>(mode | (static_cast<uint8_t>(f.observer) << kObserverShift));
  if (f.failsafe) mode = static_cast<uint8_t>(mode | kFailsafeBit);
  w.u8(mode);
  w.u8(f.guidance_state);
  w.i16(centi_i16(f.target_x_m));
  w.i16(centi_i16(f.target_y_m));
  return finish(&w, buf, kStatusFrameSize);
}

DecodeStatus check_frame(const uint8_t* buf, size_t len, FrameType* type, uint8_t* seq) {
  if (buf == nullptr || len < kHeaderSize + kCrcSize) return DecodeStatus::kBadLength;
  // CRC first: a corrupted frame must not be classified by bytes that may themselves be corrupt.
  if (util::crc16(buf, len - kCrcSize) != stored_crc(buf, len)) return DecodeStatus::kBadCrc;
  if (buf[0] != kProtocolVersion) return DecodeStatus::kBadVersion;
  const size_t expected = frame_size(buf[1]);
  if (expected == 0) return DecodeStatus::kBadType;
  if (len != expected) return DecodeStatus::kBadLength;
  if (type != nullptr) *type = static_cast<FrameType>(buf[1]);
  if (seq != nullptr) *seq = buf[2];
  return DecodeStatus::kOk;
}

DecodeStatus decode_sensor_frame(const uint8_t* buf, size_t len, SensorFrame* out) {
  const DecodeStatus st = check_expected(buf, len, FrameType::kSensor);
  if (st != DecodeStatus::kOk) return st;
  ByteReader r(buf + kHeaderSize, len - kHeaderSize - kCrcSize);
  SensorFrame f;
  f.seq = buf[2];
  f.t_ms = r.u32();
  f.v_left_m_s = from_milli(r.i16());
  f.v_right_m_s = from_milli(r.i16());
  f.ticks_left = r.i16();
  f.ticks_right = r.i16();
  f.yaw_rate_rad_s = from_milli(r.i16());
  f.yaw_rad = decode_angle(r.i16());
  f.compass_yaw_rad = decode_angle(r.i16());
  f.sonar_left_m = from_milli(r.u16());
  f.sonar_middle_m = from_milli(r.u16());
  f.sonar_right_m = from_milli(r.u16());
  const uint16_t word = r.u16();
  const uint8_t s_left = static_cast<uint8_t>((word >> kSonarLeftShift) & kSonarStatusMask);
  const uint8_t s_middle = static_cast<uint8_t>((word >> kSonarMiddleShift) & kSonarStatusMask);
  const uint8_t s_right = static_cast<uint8_t>((word >> kSonarRightShift) & kSonarStatusMask);
  if (s_left > kSonarStatusMax || s_middle > kSonarStatusMax || s_right > kSonarStatusMax ||
      (word & kSensorReservedBits) != 0) {
    return DecodeStatus::kBadValue;
  }
  f.sonar_left_status = static_cast<SonarStatus>(s_left);
  f.sonar_middle_status = static_cast<SonarStatus>(s_middle);
  f.sonar_right_status = static_cast<SonarStatus>(s_right);
  f.line_code = static_cast<uint8_t>((word >> kLineShift) & kLineMask);
  f.compass_valid = (word & kCompassValidBit) != 0;
  f.gyro_valid = (word & kGyroValidBit) != 0;
  if (!r.ok()) return DecodeStatus::kBadLength;
  if (out != nullptr) *out = f;
  return DecodeStatus::kOk;
}

DecodeStatus decode_gps_frame(const uint8_t* buf, size_t len, GpsFrame* out) {
  const DecodeStatus st = check_expected(buf, len, FrameType::kGps);
  if (st != DecodeStatus::kOk) return st;
  ByteReader r(buf + kHeaderSize, len - kHeaderSize - kCrcSize);
  GpsFrame f;
  f.seq = buf[2];
  f.t_ms = r.u32();
  f.lat_e7 = r.i32();
  f.lon_e7 = r.i32();
  f.quality = r.u8();
  f.satellites = r.u8();
  const uint8_t hdop = r.u8();
  f.hdop = hdop == kHdopUnknown ? NAN : static_cast<float>(hdop) / kHdopLsbPerUnit;
  f.age_ms = r.u16();
  if (!r.ok()) return DecodeStatus::kBadLength;
  if (out != nullptr) *out = f;
  return DecodeStatus::kOk;
}

DecodeStatus decode_status_frame(const uint8_t* buf, size_t len, StatusFrame* out) {
  const DecodeStatus st = check_expected(buf, len, FrameType::kStatus);
  if (st != DecodeStatus::kOk) return st;
  ByteReader r(buf + kHeaderSize, len - kHeaderSize - kCrcSize);
  StatusFrame f;
  f.seq = buf[2];
  f.ack_seq = r.u8();
  f.t_ms = r.u32();
  f.x_m = from_centi(r.i16());
  f.y_m = from_centi(r.i16());
  f.yaw_rad = decode_angle(r.i16());
  f.v_cmd_m_s = from_milli(r.i16());
  f.yaw_rate_cmd_rad_s = from_milli(r.i16());
  f.pwm_left = r.u8();
  f.pwm_right = r.u8();
  const uint8_t drive = r.u8();
  const uint8_t mode = r.u8();
  if ((drive & kDriveReservedBits) != 0 || (mode & kModeReservedBits) != 0) return DecodeStatus::kBadValue;
  f.dir_left = static_cast<MotorDirection>(drive & kDirMask);
  f.dir_right = static_cast<MotorDirection>((drive >> kDirRightShift) & kDirMask);
  f.mode = static_cast<Mode>(mode & kModeBit);
  f.observer = static_cast<ObserverKind>((mode >> kObserverShift) & kObserverMask);
  f.failsafe = (mode & kFailsafeBit) != 0;
  f.guidance_state = r.u8();
  f.target_x_m = from_centi(r.i16());
  f.target_y_m = from_centi(r.i16());
  if (!r.ok()) return DecodeStatus::kBadLength;
  if (out != nullptr) *out = f;
  return DecodeStatus::kOk;
}

}  // namespace link
}  // namespace rover
