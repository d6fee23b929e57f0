// SPDX-License-Identifier: MIT
#pragma once
// Time keeping shared by the boards: a millisecond clock that stays continuous across the 71.6 min
// wrap of micros(), and deadline tests on the wrapping microsecond clock. Time is always passed in.
#include <stdint.h>

namespace rover {
namespace app {

/// now_us is at or after due_us on the wrapping micros() clock (valid for gaps below 2^31 us).
inline bool time_reached(uint32_t now_us, uint32_t due_us) { return static_cast<int32_t>(now_us - due_us) >= 0; }

/// Next deadline after due_us was met: one period later, or one period from now if the caller fell
/// more than a period behind (a slow tick must not cause a burst of catch-up work).
inline uint32_t next_deadline(uint32_t now_us, uint32_t due_us, uint32_t period_us) {
  const uint32_t next = due_us + period_us;
  return time_reached(now_us, next) ? now_us + period_us : next;
}

/// Milliseconds since now_us / 1000 of the first advance(), counted from successive micros()
/// differences so that it does not jump when micros() wraps.
class MsClock {
 public:
  /// Feed the current micros(); call at least once every 71 minutes.
  void advance(uint32_t now_us) {
    if (!_started) {
      _started = true;
      _ms = now_us / 1000u;
      _rem_us = static_cast<uint16_t>(now_us % 1000u);
    } else {
      const uint32_t total = (now_us - _last_us) + _rem_us;
      _ms += total / 1000u;
      _rem_us = static_cast<uint16_t>(total % 1000u);
    }
    _last_us = now_us;
  }
  /// Clock value [ms].
  uint32_t ms() const { return _ms; }
  /// False until the first advance().
  bool started() const { return _started; }

 private:
  uint32_t _ms{0};
  uint32_t _last_us{0};
  uint16_t _rem_us{0};
  bool _started{false};
};

}  // namespace app
}  // namespace rover
