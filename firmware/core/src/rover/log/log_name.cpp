// SPDX-License-Identifier: MIT
#include "rover/log/log_name.h"

#include "rover/log/fixed_text.h"
#include "rover/util/flash.h"

namespace rover {
namespace log {
namespace {

constexpr uint8_t kDigits = 5;

char upper(char c) { return (c >= 'a' && c <= 'z') ? static_cast<char>(c - 'a' + 'A') : c; }

// literal is a flash string (ROVER_PSTR).
bool matches(const char* name, size_t pos, const char* literal) {
  for (size_t i = 0;; ++i) {
    const char c = util::flash_char(literal + i);
    if (c == '\0') return true;
    if (upper(name[pos + i]) != c) return false;  // a NUL in name mismatches and stops
  }
}

}  // namespace

bool format_log_name(uint32_t number, char* buf, size_t capacity) {
  if (buf == nullptr) return false;
  if (number > kMaxLogNumber || capacity < kLogNameChars + 1) {
    if (capacity > 0) buf[0] = '\0';
    return false;
  }
  TextWriter w(buf, capacity);
  w.put_flash_str(ROVER_PSTR("LOG"));
  // put_fixed pads to decimals + 1 digits; with zero decimals, pad by hand to five digits.
  for (uint32_t p = 10000u; p > 1u && number < p; p /= 10u) w.put_char('0');
  w.put_u32(number);
  w.put_flash_str(ROVER_PSTR(".CSV"));
  return !w.truncated() && w.length() == kLogNameChars;
}

bool parse_log_name(const char* name, uint32_t* number) {
  if (name == nullptr || !matches(name, 0, ROVER_PSTR("LOG"))) return false;
  uint32_t n = 0;
  for (uint8_t i = 0; i < kDigits; ++i) {
    const char c = name[3 + i];
    if (c < '0' || c > '9') return false;
    n = n * 10u + static_cast<uint32_t>(c - '0');
  }
  if (!matches(name, 3 + kDigits, ROVER_PSTR(".CSV")) || name[kLogNameChars] != '\0') return false;
  if (number != nullptr) *number = n;
  return true;
}

bool next_log_number(bool any_existing, uint32_t highest_existing, uint32_t* next) {
  if (!any_existing) {
    if (next != nullptr) *next = kFirstLogNumber;
    return true;
  }
  if (highest_existing >= kMaxLogNumber) return false;
  if (next != nullptr) *next = highest_existing + 1u;
  return true;
}

bool LogNameScanner::add(const char* name) {
  uint32_t n;
  if (!parse_log_name(name, &n)) return false;
  if (!_any || n > _highest) _highest = n;
  _any = true;
  return true;
}

bool LogNameScanner::next_name(char* buf, size_t capacity) const {
  uint32_t n;
  if (!next_number(&n)) {
    if (buf != nullptr && capacity > 0) buf[0] = '\0';
    return false;
  }
  return format_log_name(n, buf, capacity);
}

}  // namespace log
}  // namespace rover
