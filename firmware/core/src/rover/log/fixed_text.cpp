// SPDX-License-Identifier: MIT
#include "rover/log/fixed_text.h"

#include <string.h>

#include "rover/util/flash.h"

namespace rover {
namespace log {
namespace {

constexpr uint32_t kPow10[10] ROVER_PROGMEM = {1u,      10u,      100u,      1000u,      10000u,
                                               100000u, 1000000u, 10000000u, 100000000u, 1000000000u};

constexpr uint16_t kPow10Small[4] ROVER_PROGMEM = {1u, 10u, 100u, 1000u};

uint32_t power_of_ten(int8_t k) { return util::flash_read(&kPow10[k]); }

// Compares with immediates rather than walking the table: kPow10 is in flash on the AVR, where
// each entry costs four LPM, and this runs for every number of every log row.
uint8_t digit_count(uint32_t v) {
  if (v < 100000u) {
    if (v < 100u) return v < 10u ? 1 : 2;
    if (v < 10000u) return v < 1000u ? 3 : 4;
    return 5;
  }
  if (v < 10000000u) return v < 1000000u ? 6 : 7;
  if (v < 1000000000u) return v < 100000000u ? 8 : 9;
  return 10;
}

bool is_digit(char c) { return c >= '0' && c <= '9'; }

// mag * 10 + digit, false on uint32 overflow.
bool push_digit(uint32_t* mag, uint8_t digit) {
  if (*mag > (UINT32_MAX - digit) / 10u) return false;
  *mag = *mag * 10u + digit;
  return true;
}

}  // namespace

TextWriter::TextWriter(char* buf, size_t capacity) : _buf(buf), _cap(buf == nullptr ? 0 : capacity) {
  if (_cap > 0) _buf[0] = '\0';
}

void TextWriter::put_char(char c) {
  if (_truncated) return;
  if (_len + 1 >= _cap) {  // keep room for the NUL
    _truncated = true;
    return;
  }
  _buf[_len++] = c;
  _buf[_len] = '\0';
}

void TextWriter::put_str(const char* s) {
  if (s == nullptr) return;
  while (*s != '\0') put_char(*s++);
}

void TextWriter::put_flash_str(const char* flash_s) {
  if (flash_s == nullptr) return;
  for (char c = util::flash_char(flash_s); c != '\0'; c = util::flash_char(++flash_s)) put_char(c);
}

void TextWriter::put_chars(const char* s, size_t n) {
  if (!_truncated && _len + n < _cap) {  // all of it and the NUL fit: one copy
    memcpy(_buf + _len, s, n);
    _len += n;
    _buf[_len] = '\0';
    return;
  }
  for (size_t i = 0; i < n; ++i) put_char(s[i]);  // cut off exactly where put_char stops
}

void TextWriter::put_digits(uint32_t magnitude, uint8_t min_digits, uint8_t decimals) {
  uint8_t n = digit_count(magnitude);
  if (n < min_digits) n = min_digits;
  // Built locally and appended in one piece: on the AVR, put_char's checks per character cost more
  // than the digits themselves, and a log row is ~270 characters every 50 ms.
  char text[kMaxNumberChars];
  uint8_t len = 0;
  for (int8_t k = static_cast<int8_t>(n - 1); k >= 0; --k) {
    if (decimals > 0 && k == decimals - 1) text[len++] = '.';
    char digit = '0';
    if (k < 4) {
      // Here magnitude < 10^(k+1) <= 10^4: 16-bit steps, half the work of 32-bit ones on the AVR
      // (and most digits of a log row are among the last four of their number).
      uint16_t m = static_cast<uint16_t>(magnitude);
      const uint16_t step = util::flash_read(&kPow10Small[k]);
      while (m >= step) {
        m = static_cast<uint16_t>(m - step);
        ++digit;
      }
      magnitude = m;
    } else {
      const uint32_t step = power_of_ten(k);
      while (magnitude >= step) {
        magnitude -= step;
        ++digit;
      }
    }
    text[len++] = digit;
  }
  put_chars(text, len);
}

void TextWriter::put_u32(uint32_t v) { put_digits(v, 1, 0); }

void TextWriter::put_fixed(int32_t raw, uint8_t decimals) {
  if (decimals > kMaxDecimals) decimals = kMaxDecimals;
  // Magnitude in uint32 so that INT32_MIN has one too.
  const uint32_t mag = raw < 0 ? 0u - static_cast<uint32_t>(raw) : static_cast<uint32_t>(raw);
  if (raw < 0) put_char('-');
  put_digits(mag, static_cast<uint8_t>(decimals + 1u), decimals);
}

bool parse_fixed(const char* s, size_t len, uint8_t decimals, int32_t* out) {
  if (s == nullptr || len == 0 || decimals > kMaxDecimals) return false;
  size_t i = 0;
  bool negative = false;
  if (s[0] == '-' || s[0] == '+') {
    negative = s[0] == '-';
    ++i;
  }
  uint32_t mag = 0;
  uint8_t digits = 0;
  for (; i < len && is_digit(s[i]); ++i, ++digits) {
    if (!push_digit(&mag, static_cast<uint8_t>(s[i] - '0'))) return false;
  }
  uint8_t frac = 0;
  bool round_up = false;
  if (i < len && s[i] == '.') {
    ++i;
    for (; i < len && is_digit(s[i]); ++i, ++digits) {
      if (frac < decimals) {
        if (!push_digit(&mag, static_cast<uint8_t>(s[i] - '0'))) return false;
        ++frac;
      } else if (frac == decimals) {
        round_up = s[i] >= '5';  // the first dropped digit decides
        ++frac;
      }
    }
  }
  if (i != len || digits == 0) return false;
  for (; frac < decimals; ++frac) {
    if (!push_digit(&mag, 0)) return false;
  }
  if (round_up) {
    if (mag == UINT32_MAX) return false;
    ++mag;
  }
  const uint32_t limit = negative ? 2147483648u : 2147483647u;
  if (mag > limit) return false;
  *out = negative ? static_cast<int32_t>(0u - mag) : static_cast<int32_t>(mag);
  return true;
}

bool parse_u32(const char* s, size_t len, uint32_t* out) {
  if (s == nullptr || len == 0) return false;
  uint32_t v = 0;
  for (size_t i = 0; i < len; ++i) {
    if (!is_digit(s[i]) || !push_digit(&v, static_cast<uint8_t>(s[i] - '0'))) return false;
  }
  *out = v;
  return true;
}

}  // namespace log
}  // namespace rover
