// SPDX-License-Identifier: MIT
#pragma once
// The run's modes as configuration (ARCHITECTURE.md "The boards"): task (target / line), position
// observer, seed-or-default variant of each algorithm, indoor/outdoor, and the target (relative to
// the start pose, or a GPS position). THIS header holds the defaults (the member initialisers of
// BoardConfig); both boards read the same struct and each uses the fields it needs.
// Runtime selection: a serial command line (apply_command) and a compact EEPROM image
// (encode_config / decode_config: magic, version, CRC-8), so nothing is chosen by editing code.
#include <stddef.h>
#include <stdint.h>

#include "rover/link/frames.h"

namespace rover {
namespace app {

/// Which algorithm of a module runs: the seed's (the measured baseline) or the project default.
enum class Variant : uint8_t { kSeed = 0, kDefault = 1 };

/// How the target is given.
enum class TargetKind : uint8_t {
  kRelative = 0,  ///< (target_x_m, target_y_m) in the start frame: origin at the start, x ahead, y left
  kGps = 1,       ///< (target_lat_e7, target_lon_e7), projected into local ENU about the GPS origin
};

/// Where the robot runs.
enum class Environment : uint8_t {
  kIndoor = 0,   ///< no GPS: GPS frames are ignored by the observers
  kOutdoor = 1,  ///< GPS fixes are fed to the observer (kalman, ekf, locator use them)
};

/// Every mode the boards can be switched between, with the defaults the robot should use.
struct BoardConfig {
  /// Task: reach a target avoiding obstacles, or follow a line.
  link::Mode mode{link::Mode::kTarget};
  /// Position observer on the motor board.
  link::ObserverKind observer{link::ObserverKind::kDeadReckoning};
  /// Potential field (target) and line follower (line): seed laws/table or the default.
  Variant guidance{Variant::kDefault};
  /// Wheel speed (sensor board): seed = counted edges per 500 ms, default = edge periods.
  Variant speed{Variant::kDefault};
  /// Heading fusion (sensor board): seed rule or gated complementary filter with bias.
  Variant heading{Variant::kDefault};
  /// The observer's algorithm (Euler, no gate) or the default (exact arc, chi-square gate).
  Variant estimator{Variant::kDefault};
  /// Controller cascade: the seed's gains (unstable with the CCW heading) or the default.
  Variant control{Variant::kDefault};
  Environment environment{Environment::kIndoor};
  TargetKind target_kind{TargetKind::kRelative};
  /// Relative target, start frame (x ahead, y left at the start) [m]; |value| <= kMaxTargetM.
  float target_x_m{4.0f};
  float target_y_m{0.0f};
  /// GPS target [1e-7 deg] (the seed's test site by default).
  int32_t target_lat_e7{503777990};
  int32_t target_lon_e7{-41268230};
  /// Origin of the local ENU frame for GPS (MODEL.md section 12; the seed's 50.377799, -4.126823) [1e-7 deg].
  int32_t origin_lat_e7{503777990};
  int32_t origin_lon_e7{-41268230};
};

/// Largest relative target coordinate: the status frame carries +-327.67 m [m].
constexpr float kMaxTargetM = 327.0f;

/// True when every field is in range (enums defined, target finite and within kMaxTargetM,
/// latitudes within +-90 deg, longitudes within +-180 deg).
bool config_valid(const BoardConfig& config);

// ---- EEPROM image -------------------------------------------------------------------------------
// [0..1] magic 'M' 'R'  [2] version  [3] mode  [4] observer  [5] variant bits (1 = default:
// b0 guidance, b1 speed, b2 heading, b3 estimator, b4 control; b5..b7 zero)  [6] environment
// [7] target kind  [8..11] target_x f32  [12..15] target_y f32  [16..19] target lat i32
// [20..23] target lon i32  [24..27] origin lat i32  [28..31] origin lon i32  [32] CRC-8 of 0..31.
// Little-endian, written field by field (never a memcpy of the struct).

/// Layout version in byte 2; any layout change increments it (an old image then reads kBadVersion).
constexpr uint8_t kConfigVersion = 1;
/// Encoded size [bytes].
constexpr size_t kConfigSize = 33;

/// Outcome of decode_config.
enum class ConfigStatus : uint8_t {
  kOk = 0,
  kBadLength = 1,   ///< not kConfigSize bytes
  kBadMagic = 2,    ///< not a config image (blank EEPROM reads 0xFF)
  kBadCrc = 3,      ///< corrupted
  kBadVersion = 4,  ///< written by firmware with another layout
  kBadValue = 5,    ///< intact but a field is out of range
};

/// Short lower-case name ("ok", "bad_crc", ...).
const char* config_status_name(ConfigStatus status);
/// The same name in flash on the AVR (rover/util/flash.h; e.g. the HAL prints it as an F() string).
const char* config_status_name_flash(ConfigStatus status);

/// Write the image into buf; returns kConfigSize, or 0 when capacity is too small or the config
/// is not config_valid().
size_t encode_config(const BoardConfig& config, uint8_t* buf, size_t capacity);
/// Read an image; *out is written only on kOk (so a caller keeps its defaults otherwise).
ConfigStatus decode_config(const uint8_t* buf, size_t len, BoardConfig* out);

// ---- Serial command line ------------------------------------------------------------------------
// One command per line, words separated by spaces or tabs, case-insensitive, CR/LF ignored:
//   mode target|line                 observer dead_reckoning|dr|kalman|kf|ekf|locator
//   guidance|speed|heading|estimator|control default|seed      variants default|seed (all five)
//   env|environment indoor|outdoor   target X_M Y_M (relative)  target gps LAT_DEG LON_DEG
//   origin LAT_DEG LON_DEG           defaults (everything back to the defaults above)
// Numbers: optional sign, digits, optional '.' and digits (no exponent), parsed by
// log::parse_fixed into integers (metres to 3 decimals, degrees to 7): no heap, no sscanf, no float
// parsing library.

/// Outcome of apply_command.
enum class CommandResult : uint8_t {
  kOk = 0,
  kEmpty = 1,             ///< blank line (nothing changed; not an error for a terminal)
  kUnknownCommand = 2,    ///< first word is no command
  kBadArgument = 3,       ///< a word is not a value the command takes, or a number is malformed
  kMissingArgument = 4,   ///< too few words
  kTooManyArguments = 5,  ///< extra words after a complete command
  kOutOfRange = 6,        ///< a number outside the field's range
};

/// Short lower-case name ("ok", "unknown_command", ...) for the serial reply.
const char* command_result_name(CommandResult result);
/// The same name in flash on the AVR.
const char* command_result_name_flash(CommandResult result);

/// Parse one command line of len characters (need not be NUL-terminated) and apply it to *config.
/// *config changes only on kOk.
CommandResult apply_command(const char* line, size_t len, BoardConfig* config);
/// Same, for a NUL-terminated line.
CommandResult apply_command(const char* line, BoardConfig* config);

/// Name of a mode / observer / variant / environment as the command line spells it.
const char* mode_name(link::Mode mode);
const char* observer_name(link::ObserverKind observer);
const char* variant_name(Variant variant);
const char* environment_name(Environment environment);
/// The same names in flash on the AVR (equal to the above on the host).
const char* mode_name_flash(link::Mode mode);
const char* observer_name_flash(link::ObserverKind observer);
const char* variant_name_flash(Variant variant);
const char* environment_name_flash(Environment environment);

}  // namespace app
}  // namespace rover
