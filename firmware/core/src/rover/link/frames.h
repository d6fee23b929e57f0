// SPDX-License-Identifier: MIT
#pragma once
// The frames between the boards, as decoded structs in SI units. The byte layout (offsets, scaling,
// CRC, versioning rule, I2C and UART transactions) is in docs/protocol.md and frame_codec.h; the
// codec quantises to the documented resolutions and saturates at the documented ranges.
//   sensor board -> motor board: SensorFrame every control tick, GpsFrame on each new GPS fix
//   motor board -> sensor board: StatusFrame (read back by the sensor board, the I2C master)
// GPS has its own frame because one frame with a full lat/lon fix would not fit the 32-byte Wire
// buffer (nor the 32 bytes that keep the CRC-16 at Hamming distance 5, see crc16.h), and fixes
// come at 1-10 Hz, not at the control rate.
#include <stddef.h>
#include <stdint.h>

namespace rover {
namespace link {

/// Layout version carried in byte 0; any change to any frame's layout increments it.
/// 2: CRC-8 replaced by a 2-byte CRC-16 (every frame one byte longer).
constexpr uint8_t kProtocolVersion = 2;
/// 7-bit I2C address of the motor board (the slave); 0x08 is the lowest non-reserved address and
/// clashes with nothing on the bus (MPU6050 0x68/0x69, HMC5883L 0x1E, QMC5883L 0x0D, PCF8574 LCD 0x20-0x27/0x38-0x3F).
constexpr uint8_t kI2cAddress = 0x08;
/// The sensor board's other traffic waits this long after each sensor frame, half the 20 ms frame
/// period: the status read (I2C) and any GPS frame that completed meanwhile. By then the motor
/// board's control step for the frame is over, so their interrupts (~0.4 ms for a status read
/// at 100 kHz, ~0.2 ms for a GPS frame) never lengthen it, and the status read answers the frame
/// just sent (ack_seq) rather than the one before.
constexpr uint32_t kStatusReadDelayUs = 10000;
/// Arduino Wire/twi buffer (BUFFER_LENGTH, TWI_BUFFER_LENGTH): the longest I2C transfer.
constexpr size_t kWireBufferSize = 32;

/// Byte 1 of a frame. High nibble: 1 = sent by the sensor board, 2 = sent by the motor board.
enum class FrameType : uint8_t {
  kSensor = 0x11,  ///< SensorFrame
  kGps = 0x12,     ///< GpsFrame
  kStatus = 0x21,  ///< StatusFrame
};

/// Outcome of one sonar echo; the same values as rover::sensing::SonarStatus (3 bits on the wire).
enum class SonarStatus : uint8_t {
  kOk = 0,
  kNoEcho = 1,
  kTooClose = 2,
  kTooFar = 3,
  kTimeout = 4,
};

/// Motor shield command of one side (L293D): both low, forward, backward, or both high (brake).
enum class MotorDirection : uint8_t { kRelease = 0, kForward = 1, kBackward = 2, kBrake = 3 };

/// Task of the run.
enum class Mode : uint8_t { kTarget = 0, kLine = 1 };

/// Position observer running on the motor board.
enum class ObserverKind : uint8_t { kDeadReckoning = 0, kKalman = 1, kEkf = 2, kLocator = 3 };

/// Sensor board -> motor board, every control tick.
struct SensorFrame {
  /// Sender's frame counter (shared by SensorFrame and GpsFrame), wraps 255 -> 0.
  uint8_t seq{0};
  /// Sensor board clock at the measurement [ms] (millis(), wraps at 2^32).
  uint32_t t_ms{0};
  /// Left / right tread speed, signed by the commanded direction [m/s]; wire: int16 mm/s.
  float v_left_m_s{0.0f};
  float v_right_m_s{0.0f};
  /// Low 16 bits of the signed encoder edge counters (wrap); odometry uses tick_delta().
  int16_t ticks_left{0};
  int16_t ticks_right{0};
  /// Gyro yaw rate, bias-corrected, CCW positive [rad/s]; wire: int16 mrad/s.
  float yaw_rate_rad_s{0.0f};
  /// Fused heading, world ENU, CCW from East, (-pi, pi] [rad]; wire: int16 pi/32768 rad.
  float yaw_rad{0.0f};
  /// Compass heading converted to yaw, same frame and wire format [rad].
  float compass_yaw_rad{0.0f};
  /// Compass reading plausible (calibrated, field magnitude within limits).
  bool compass_valid{false};
  /// Gyro readings valid (device answered, not frozen).
  bool gyro_valid{false};
  /// Sonar ranges left / middle / right [m]; wire: uint16 mm.
  float sonar_left_m{0.0f};
  float sonar_middle_m{0.0f};
  float sonar_right_m{0.0f};
  SonarStatus sonar_left_status{SonarStatus::kNoEcho};
  SonarStatus sonar_middle_status{SonarStatus::kNoEcho};
  SonarStatus sonar_right_status{SonarStatus::kNoEcho};
  /// IR line sensors as L<<2 | M<<1 | R, 1 = line seen (rover::sensing::LineState::code()).
  uint8_t line_code{0};
};

/// Sensor board -> motor board, once per new GPS fix.
struct GpsFrame {
  /// Sender's frame counter (shared with SensorFrame).
  uint8_t seq{0};
  /// Sensor board clock when the frame was built [ms].
  uint32_t t_ms{0};
  /// WGS-84 latitude / longitude [1e-7 deg] (~1.1 cm); kept integer because a float has ~0.4 m
  /// resolution at these magnitudes.
  int32_t lat_e7{0};
  int32_t lon_e7{0};
  /// GGA fix quality (0 no fix, 1 GPS, 2 DGPS, 4 RTK fixed, 5 RTK float, 6 dead reckoning, ...).
  uint8_t quality{0};
  /// Satellites used in the fix.
  uint8_t satellites{0};
  /// Horizontal dilution of precision, 0..25.4; NaN = unknown; wire: uint8 0.1, 255 = unknown.
  float hdop{0.0f};
  /// Time from the end of the fix's sentence to t_ms [ms], saturating at 65535.
  uint16_t age_ms{0};
};

/// Motor board -> sensor board, prepared every control tick, read by the I2C master.
struct StatusFrame {
  /// Motor board's own frame counter.
  uint8_t seq{0};
  /// seq of the last valid frame the motor board received from the sensor board.
  uint8_t ack_seq{0};
  /// Motor board clock [ms].
  uint32_t t_ms{0};
  /// Pose estimate, world ENU [m], +-327.67 m; wire: int16 cm.
  float x_m{0.0f};
  float y_m{0.0f};
  /// Pose estimate yaw, (-pi, pi] [rad]; wire: int16 pi/32768 rad.
  float yaw_rad{0.0f};
  /// Commanded forward speed [m/s]; wire: int16 mm/s.
  float v_cmd_m_s{0.0f};
  /// Commanded yaw rate, CCW positive [rad/s]; wire: int16 mrad/s.
  float yaw_rate_cmd_rad_s{0.0f};
  /// PWM duty per side, 0..255.
  uint8_t pwm_left{0};
  uint8_t pwm_right{0};
  MotorDirection dir_left{MotorDirection::kRelease};
  MotorDirection dir_right{MotorDirection::kRelease};
  Mode mode{Mode::kTarget};
  ObserverKind observer{ObserverKind::kDeadReckoning};
  /// Failsafe active: no valid frame for too long, motors braked.
  bool failsafe{false};
  /// Guidance state code (line follower or potential-field state id, defined by guidance).
  uint8_t guidance_state{0};
  /// Current target, world ENU [m], +-327.67 m; wire: int16 cm.
  float target_x_m{0.0f};
  float target_y_m{0.0f};
};

/// Signed edges between two ticks_* samples, correct across the 16-bit wrap while fewer than
/// 32768 edges (175 m of tread) pass between them.
inline int16_t tick_delta(int16_t now, int16_t before) {
  return static_cast<int16_t>(static_cast<uint16_t>(static_cast<uint16_t>(now) - static_cast<uint16_t>(before)));
}

}  // namespace link
}  // namespace rover
