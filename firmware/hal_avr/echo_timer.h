// SPDX-License-Identifier: MIT
#pragma once
// HC-SR04 echo pulse capture without pulseIn(): the pin-change interrupt timestamps the echo's
// edges (on_edge), the loop collects the result (poll). The module raises ECHO about 0.5 ms after
// the trigger and holds it for the round trip time, or ~38 ms when nothing echoes. Results:
// the pulse width; 0 when no rising edge came within rise_timeout_us (module missing, or the line
// stuck high: sensing::SonarStatus::kNoEcho); the elapsed time once the pulse has lasted
// max_pulse_us (above sensing::SonarParams::timeout_us: kTimeout), so the loop need not wait for
// the module's 38 ms no-target pulse. Portable; on the AVR, arm() and poll() run with interrupts off.
#include <stdint.h>

namespace rover {
namespace hal {

struct EchoTimerParams {
  /// No rising edge this long after the trigger: no pulse [us].
  uint32_t rise_timeout_us{10000};
  /// A pulse still high after this long is reported at this length [us].
  uint32_t max_pulse_us{30000};
};

class EchoTimer {
 public:
  explicit EchoTimer(const EchoTimerParams& params = EchoTimerParams()) : _params(params) {}

  /// Start a measurement for a trigger sent at trigger_us [us]; a measurement in progress is dropped.
  void arm(uint32_t trigger_us) {
    _t0_us = trigger_us;
    _phase = kWaitRise;
  }
  /// Echo pin changed to `high` at t_us [us] (interrupt).
  void on_edge(bool high, uint32_t t_us) {
    if (_phase == kWaitRise && high) {
      _rise_us = t_us;
      _phase = kHigh;
    } else if (_phase == kHigh && !high) {
      _fall_us = t_us;
      _phase = kDone;
    }
  }
  /// True once per armed measurement when it has a result, written to *echo_us [us]. now_us may
  /// be older than an edge the interrupt stamped after the loop read the clock: elapsed times are
  /// signed, so such an edge is simply not old enough yet.
  bool poll(uint32_t now_us, uint32_t* echo_us) {
    switch (_phase) {
      case kDone:
        *echo_us = _fall_us - _rise_us;
        break;
      case kWaitRise:
        if (elapsed(now_us, _t0_us) < static_cast<int32_t>(_params.rise_timeout_us)) return false;
        *echo_us = 0;
        break;
      case kHigh:
        if (elapsed(now_us, _rise_us) < static_cast<int32_t>(_params.max_pulse_us)) return false;
        *echo_us = now_us - _rise_us;
        break;
      default:
        return false;
    }
    _phase = kIdle;
    return true;
  }
  /// A measurement is in progress.
  bool armed() const { return _phase != kIdle; }
  const EchoTimerParams& params() const { return _params; }

 private:
  static int32_t elapsed(uint32_t now_us, uint32_t since_us) { return static_cast<int32_t>(now_us - since_us); }

  static constexpr uint8_t kIdle = 0;
  static constexpr uint8_t kWaitRise = 1;
  static constexpr uint8_t kHigh = 2;
  static constexpr uint8_t kDone = 3;

  EchoTimerParams _params;
  volatile uint8_t _phase{kIdle};
  volatile uint32_t _t0_us{0};
  volatile uint32_t _rise_us{0};
  volatile uint32_t _fall_us{0};
};

}  // namespace hal
}  // namespace rover
