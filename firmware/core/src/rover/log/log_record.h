// SPDX-License-Identifier: MIT
#pragma once
// The SD / serial log record: one CSV row per record, every kLogPeriodMs on the sensor board, after
// one header line. One declarative column table (name with SI unit, kind, decimals, range) drives
// the header, the formatter, the parser, and docs/log-format.md; the tools parse logs with this
// parser through the bindings, so the format has exactly one definition.
// Numbers are fixed-point (fixed_text.h): a value is rounded to the column's decimals and clamped
// to its range; NaN is written "nan" (real columns only). Rows end in "\n".
#include <stddef.h>
#include <stdint.h>

namespace rover {
namespace log {

/// Period of the log record on the sensor board [ms].
constexpr uint32_t kLogPeriodMs = 50;

/// One row: what the sensor board measured plus the motor board's last status frame.
struct LogRecord {
  uint32_t t_ms{0};              ///< sensor board clock [ms]
  float v_left_m_s{0.0f};        ///< left tread speed [m/s]
  float v_right_m_s{0.0f};       ///< right tread speed [m/s]
  int32_t ticks_left{0};         ///< signed encoder edges since start
  int32_t ticks_right{0};
  float yaw_rate_rad_s{0.0f};    ///< gyro yaw rate, CCW positive [rad/s]
  float yaw_rad{0.0f};           ///< fused heading, ENU, CCW from East [rad]
  float compass_yaw_rad{0.0f};   ///< compass heading as yaw [rad]
  bool compass_valid{false};
  bool gyro_valid{false};
  float sonar_left_m{0.0f};      ///< sonar ranges [m]
  float sonar_middle_m{0.0f};
  float sonar_right_m{0.0f};
  uint8_t sonar_left_status{0};  ///< rover::sensing::SonarStatus values (0 ok .. 4 timeout)
  uint8_t sonar_middle_status{0};
  uint8_t sonar_right_status{0};
  uint8_t line_code{0};          ///< IR sensors L<<2 | M<<1 | R, 1 = line seen
  int32_t gps_lat_e7{0};         ///< latitude of the last fix [1e-7 deg]
  int32_t gps_lon_e7{0};         ///< longitude of the last fix [1e-7 deg]
  uint8_t gps_quality{0};        ///< GGA fix quality, 0 = no fix
  uint8_t gps_satellites{0};
  float gps_hdop{0.0f};          ///< NaN = unknown
  uint32_t gps_age_ms{0};        ///< age of the last fix [ms]; 4294967295 = no fix yet
  float est_x_m{0.0f};           ///< motor board pose estimate, ENU [m]
  float est_y_m{0.0f};
  float est_yaw_rad{0.0f};
  float cmd_v_m_s{0.0f};         ///< commanded forward speed [m/s]
  float cmd_yaw_rate_rad_s{0.0f};
  uint8_t pwm_left{0};           ///< 0..255
  uint8_t pwm_right{0};
  uint8_t dir_left{0};           ///< rover::link::MotorDirection values (0 release, 1 fwd, 2 back, 3 brake)
  uint8_t dir_right{0};
  uint8_t mode{0};               ///< rover::link::Mode (0 target, 1 line)
  uint8_t observer{0};           ///< rover::link::ObserverKind (0 dead reckoning, 1 KF, 2 EKF, 3 locator)
  bool failsafe{false};
  uint8_t guidance_state{0};
  float target_x_m{0.0f};        ///< current target, ENU [m]
  float target_y_m{0.0f};
  uint32_t link_lost{0};         ///< status frames missing from the sequence so far
  uint32_t link_rejected{0};     ///< status frames rejected (CRC, length, ...) so far
};

/// How a column's text maps to its field.
enum class ColumnKind : uint8_t {
  kUnsigned = 0,  ///< uint32, plain digits
  kInteger = 1,   ///< int32 raw value shown with `decimals` (e.g. 1e-7 deg as degrees); exact
  kReal = 2,      ///< float rounded to `decimals`; "nan" allowed
};

/// One column of the table. Ranges are in raw units (value * 10^decimals), inclusive.
struct ColumnSpec {
  const char* name;  ///< NUL-terminated; on the AVR a flash address (read it with rover/util/flash.h)
  ColumnKind kind;
  uint8_t decimals;
  int32_t min_raw;  ///< kUnsigned: 0
  int32_t max_raw;  ///< kUnsigned: unused (full uint32)
};

/// Number of columns.
constexpr uint8_t kColumnCount = 40;
/// Longest possible row including "\n" (excluding the NUL); a buffer of kMaxRowChars + 1 always fits.
constexpr size_t kMaxRowChars = 268;
/// Length of the header line including "\n" (excluding the NUL).
constexpr size_t kHeaderChars = 474;

/// Column i (i < kColumnCount; larger i gives the last column), copied out of the table (which
/// is in flash on the AVR).
ColumnSpec column_spec(uint8_t i);

/// Write the header line ("t_ms,...,link_rejected\n"). Returns its length, or 0 with buf set to ""
/// if capacity (which counts the NUL) is too small. Never writes past capacity.
size_t format_header(char* buf, size_t capacity);

/// Write one row ending in "\n". Returns its length, or 0 with buf set to "" if capacity is too
/// small: a cut-off row is never produced. Never writes past capacity.
size_t format_row(const LogRecord& record, char* buf, size_t capacity);

/// Outcome of parse_row.
enum class ParseStatus : uint8_t {
  kOk = 0,
  kEmpty = 1,           ///< blank line
  kTooFewColumns = 2,
  kTooManyColumns = 3,
  kBadField = 4,        ///< not a number of the column's kind, or outside its range
};

/// Parse one row (a trailing "\n" or "\r\n" is allowed). *out is written only on kOk; on failure
/// *bad_column (if not null) names the offending column index (for kTooFewColumns: the count seen).
ParseStatus parse_row(const char* line, size_t len, LogRecord* out, uint8_t* bad_column);

/// True if the line is this format's header (a trailing "\n" or "\r\n" allowed).
bool is_header(const char* line, size_t len);

}  // namespace log
}  // namespace rover
