// SPDX-License-Identifier: MIT
#pragma once
// Fixed-point text in and out of caller buffers, for the CSV log. avr-libc's printf has no %f
// unless the 1.5 kB float printf is linked, and its integer printf divides by 10 per digit (a
// 32-bit division is ~600 cycles on AVR); here every number is an integer with a known number of
// decimals, and digits come from subtracting powers of ten (<= 9 subtractions per digit).
#include <stddef.h>
#include <stdint.h>

namespace rover {
namespace log {

/// Longest number put_u32 / put_fixed can write ("-2147483648" is 11, "-2.147483648" is 12).
constexpr size_t kMaxNumberChars = 12;
/// Most decimals put_fixed / parse_fixed accept.
constexpr uint8_t kMaxDecimals = 9;

/// Appends text to a caller buffer that is kept NUL-terminated. Once something does not fit,
/// nothing more is written and truncated() stays true; the buffer then holds a cut-off prefix.
class TextWriter {
 public:
  /// capacity counts the terminating NUL; buf may be null only when capacity == 0.
  TextWriter(char* buf, size_t capacity);

  void put_char(char c);
  /// NUL-terminated string (null writes nothing).
  void put_str(const char* s);
  /// NUL-terminated string in flash (ROVER_PROGMEM / ROVER_PSTR, rover/util/flash.h; null
  /// writes nothing). The same as put_str on the host.
  void put_flash_str(const char* flash_s);
  /// Decimal digits of v, no sign, no padding.
  void put_u32(uint32_t v);
  /// raw / 10^decimals with exactly `decimals` digits after the point (zero padded), a leading 0
  /// before it, and '-' only for a nonzero negative: (-50, 3) -> "-0.050", (7, 0) -> "7".
  void put_fixed(int32_t raw, uint8_t decimals);

  /// Characters written so far (excluding the NUL).
  size_t length() const { return _len; }
  /// True once anything did not fit.
  bool truncated() const { return _truncated; }

 private:
  void put_digits(uint32_t magnitude, uint8_t min_digits, uint8_t decimals);
  /// n characters (no NUL needed), in one copy when they all fit.
  void put_chars(const char* s, size_t n);

  char* _buf;
  size_t _cap;
  size_t _len{0};
  bool _truncated{false};
};

/// Parse [+-]digits[.digits] into round(value * 10^decimals); more decimals than asked are rounded
/// half away from zero. False (and *out untouched) for anything else, or beyond int32.
bool parse_fixed(const char* s, size_t len, uint8_t decimals, int32_t* out);

/// Parse plain decimal digits into a uint32. False for anything else or beyond 2^32-1.
bool parse_u32(const char* s, size_t len, uint32_t* out);

}  // namespace log
}  // namespace rover
