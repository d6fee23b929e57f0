// SPDX-License-Identifier: MIT
#include "hal_avr/shield_bits.h"

namespace rover {
namespace hal {

namespace {
// AFMotor.h: MOTOR1_A 2, MOTOR1_B 3, MOTOR2_A 1, MOTOR2_B 4, MOTOR3_A 5, MOTOR3_B 7, MOTOR4_A 0, MOTOR4_B 6.
constexpr uint8_t kBitA[kShieldMotors] = {2, 1, 5, 0};
constexpr uint8_t kBitB[kShieldMotors] = {3, 4, 7, 6};
}  // namespace

uint8_t shield_bit_a(uint8_t m) { return m < kShieldMotors ? kBitA[m] : 0; }
uint8_t shield_bit_b(uint8_t m) { return m < kShieldMotors ? kBitB[m] : 0; }

uint8_t shield_set_inputs(uint8_t latch, uint8_t m, link::MotorDirection direction, bool inverted) {
  if (m >= kShieldMotors) return latch;
  const uint8_t a = static_cast<uint8_t>(1u << kBitA[m]);
  const uint8_t b = static_cast<uint8_t>(1u << kBitB[m]);
  latch = static_cast<uint8_t>(latch & ~(a | b));
  const bool fwd = direction == link::MotorDirection::kForward;
  const bool bwd = direction == link::MotorDirection::kBackward;
  if ((fwd && !inverted) || (bwd && inverted)) latch = static_cast<uint8_t>(latch | a);
  if ((bwd && !inverted) || (fwd && inverted)) latch = static_cast<uint8_t>(latch | b);
  return latch;
}

uint8_t shield_enable_pwm(const app::MotorSide& side) {
  switch (side.direction) {
    case link::MotorDirection::kForward:
    case link::MotorDirection::kBackward:
      return side.pwm;
    case link::MotorDirection::kBrake:
      return 255;
    case link::MotorDirection::kRelease:
      break;
  }
  return 0;
}

ShieldCommand shield_command(const app::MotorSide& left, const app::MotorSide& right, const ShieldLayout& layout) {
  ShieldCommand c;
  for (uint8_t m = 0; m < kShieldMotors; ++m) {
    const bool is_left = (layout.left_mask & (1u << m)) != 0;
    const app::MotorSide& s = is_left ? left : right;
    c.latch = shield_set_inputs(c.latch, m, s.direction, (layout.invert_mask & (1u << m)) != 0);
    c.pwm[m] = shield_enable_pwm(s);
  }
  return c;
}

}  // namespace hal
}  // namespace rover
