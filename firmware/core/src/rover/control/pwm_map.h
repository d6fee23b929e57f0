// SPDX-License-Identifier: MIT
#pragma once
// PWM command -> average motor voltage of the L293D shield, and its inverse for feed-forward
// (MODEL.md section 4; the seed's full polynomial, measured on the robot, and its dead band).
#include <stdint.h>

namespace rover {
namespace control {

struct PwmMapParams {
  /// Commands below this give 0 V (the motors do not turn).
  float dead_band_pwm{55.0f};
  /// V(u) = c4 u^4 + c3 u^3 + c2 u^2 + c1 u + c0 for u >= dead_band_pwm [V].
  float c4{-5.138236173e-9f};
  float c3{4.146027104e-6f};
  float c2{-1.239302393e-3f};
  float c1{0.1859126277f};
  float c0{-3.829291658f};
};

/// Monotone map between PWM (0..255) and voltage, with a tabulated inverse.
/// The inverse is a table of PWM at evenly spaced voltages: the feed-forward (twice per control
/// step) indexes it with one multiplication instead of searching a table of voltages at evenly
/// spaced PWM and dividing (0.17 -> ~0.06 ms per call on the AVR). Interpolation error 0.07 PWM
/// counts with the seed polynomial (a table at evenly spaced PWM: 0.08).
class PwmMap {
 public:
  static constexpr uint8_t kTableSize = 33;
  static constexpr float kPwmMax = 255.0f;

  explicit PwmMap(const PwmMapParams& params = PwmMapParams());

  /// Average voltage magnitude for a PWM command (clamped to 0..255) [V].
  float voltage(float pwm) const;
  /// Smallest voltage that moves the motor, V(dead_band_pwm) [V].
  float min_voltage() const { return _v_min; }
  /// Voltage at PWM 255 [V].
  float max_voltage() const { return _v_max; }
  /// PWM giving voltage v (magnitude): 0 below min_voltage() (the dead band), 255 above max_voltage().
  float pwm_for_voltage(float v) const;
  const PwmMapParams& params() const { return _params; }

 private:
  /// V(u) of the polynomial, without the dead band or clamping [V].
  float polynomial(float u) const;
  void tabulate_inverse();

  PwmMapParams _params;
  float _v_min{0.0f};           // V(dead band) [V]
  float _v_max{0.0f};           // V(255) [V]
  float _steps_per_volt{0.0f};  // table entries per volt
  float _pwm[kTableSize];       // PWM at evenly spaced voltages from _v_min to _v_max
};

}  // namespace control
}  // namespace rover
