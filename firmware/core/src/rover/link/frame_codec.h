// SPDX-License-Identifier: MIT
#pragma once
// Encode/decode of the board-to-board frames (frames.h) into explicit little-endian bytes:
//   [0] version  [1] type  [2] seq  [3..n-3] payload  [n-2..n-1] CRC-16 over bytes 0..n-3
// (rover/util/crc16.h: poly 0xC107, HD 5 up to 32-byte frames), the CRC high byte first.
// The length of a frame is fixed by its type; the transport (an I2C transfer, or a COBS packet on
// UART) delimits it. Byte-by-byte layouts: docs/protocol.md.
#include <stddef.h>
#include <stdint.h>

#include "rover/link/frames.h"

namespace rover {
namespace link {

/// version, type, seq.
constexpr size_t kHeaderSize = 3;
/// Trailing CRC-16, high byte first.
constexpr size_t kCrcSize = 2;
/// Encoded sizes [bytes], header and CRC included.
constexpr size_t kSensorFrameSize = 31;
constexpr size_t kGpsFrameSize = 22;
constexpr size_t kStatusFrameSize = 29;
/// Longest frame of this protocol version.
constexpr size_t kMaxFrameSize = 31;
/// Longest frame for which the CRC-16 keeps Hamming distance 5 (x has order 257: 257 bits -> 32 bytes).
constexpr size_t kMaxFrameSizeHd5 = 32;

static_assert(kSensorFrameSize <= kMaxFrameSize && kGpsFrameSize <= kMaxFrameSize &&
                  kStatusFrameSize <= kMaxFrameSize, "kMaxFrameSize covers every frame");
static_assert(kMaxFrameSize <= kMaxFrameSizeHd5, "frames must stay short enough for CRC-16 HD=5");
static_assert(kMaxFrameSize <= kWireBufferSize, "a frame must fit one Arduino Wire transfer");

/// Why a received frame was accepted or rejected (checked in this order).
enum class DecodeStatus : uint8_t {
  kOk = 0,
  kBadLength = 1,   ///< shorter than header + CRC, or not the size its type requires
  kBadCrc = 2,      ///< CRC mismatch: corrupted in transit
  kBadVersion = 3,  ///< intact, but another protocol version (the other board runs other firmware)
  kBadType = 4,     ///< intact, but an unknown type or not the type the caller asked for
  kBadValue = 5,    ///< intact, but a field holds an undefined value (reserved bit set, enum out of range)
};
/// Number of DecodeStatus values.
constexpr uint8_t kDecodeStatusCount = 6;

/// Short lower-case name of a status ("ok", "bad_crc", ...), for logs and the LCD.
const char* decode_status_name(DecodeStatus status);

/// Encoded size of a frame type [bytes]; 0 for a value that is no FrameType.
size_t frame_size(uint8_t type);

/// Encode into buf; returns the bytes written (the frame size), or 0 with buf untouched if capacity
/// is too small or an enum field / line_code holds an undefined value.
size_t encode_sensor_frame(const SensorFrame& frame, uint8_t* buf, size_t capacity);
size_t encode_gps_frame(const GpsFrame& frame, uint8_t* buf, size_t capacity);
size_t encode_status_frame(const StatusFrame& frame, uint8_t* buf, size_t capacity);

/// Checks length, CRC, version, type and the type's length; on kOk sets *type and *seq (either may
/// be null). Lets a receiver dispatch before decoding.
DecodeStatus check_frame(const uint8_t* buf, size_t len, FrameType* type, uint8_t* seq);

/// Decode one frame of the named type; *out is written only on kOk. A valid frame of another type
/// gives kBadType.
DecodeStatus decode_sensor_frame(const uint8_t* buf, size_t len, SensorFrame* out);
DecodeStatus decode_gps_frame(const uint8_t* buf, size_t len, GpsFrame* out);
DecodeStatus decode_status_frame(const uint8_t* buf, size_t len, StatusFrame* out);

/// Yaw [rad] -> int16 binary angle (pi/32768 rad per LSB, +pi encodes as -32768); any finite
/// angle is wrapped; NaN -> 0.
int16_t encode_angle(float yaw_rad);
/// int16 binary angle -> yaw in (-pi, pi] [rad] (-32768 decodes to +pi).
float decode_angle(int16_t raw);

}  // namespace link
}  // namespace rover
