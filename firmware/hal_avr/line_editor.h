// SPDX-License-Identifier: MIT
#pragma once
// Serial command line assembly: characters in, complete lines out. A line ends at CR, LF or CR LF;
// backspace/DEL erase; a line longer than kCapacity is reported as overflowed (and its text
// dropped) rather than cut into a shorter, different command. Portable.
#include <stdint.h>

namespace rover {
namespace hal {

class LineEditor {
 public:
  /// Longest line kept [characters] (the longest command, "target gps LAT LON" with 7 decimals, is 36).
  static constexpr uint8_t kCapacity = 40;

  /// Feed one character; true when it ended a line (then line()/length()/overflowed() describe it
  /// until the next push).
  bool push(char c) {
    if (_complete) {
      _complete = false;
      _len = 0;
      _overflow = false;
    }
    if (c == '\n' && _last_cr) {  // the LF of a CR LF: the line was already delivered
      _last_cr = false;
      return false;
    }
    _last_cr = c == '\r';
    if (c == '\r' || c == '\n') {
      _buf[_len] = '\0';
      _complete = true;
      return true;
    }
    if (c == '\b' || c == 0x7F) {
      if (_len > 0 && !_overflow) --_len;
      return false;
    }
    if (_len < kCapacity) {
      _buf[_len++] = c;
    } else {
      _overflow = true;
    }
    return false;
  }
  /// The completed line, NUL-terminated (empty when overflowed).
  const char* line() const { return _overflow ? "" : _buf; }
  uint8_t length() const { return _overflow ? 0 : _len; }
  /// The completed line was longer than kCapacity.
  bool overflowed() const { return _overflow; }

 private:
  char _buf[kCapacity + 1]{};
  uint8_t _len{0};
  bool _overflow{false};
  bool _complete{false};
  bool _last_cr{false};
};

}  // namespace hal
}  // namespace rover
