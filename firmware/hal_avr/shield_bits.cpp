// SPDX-License-Identifier: MIT
#include "hal_avr/shield_bits.h"

#include "rover/util/flash.h"

namespace rover {
namespace hal {

namespace {
// 74HC595 bits of inputs A and B of M1..M4 (AFMotor.h: MOTOR1_A 2, MOTOR1_B 3, MOTOR2_A 1,
// MOTOR2_B 4, MOTOR3_A 5, MOTOR3_B 7, MOTOR4_A 0, MOTOR4_B 6), kept as masks: on the AVR a shift
// by a variable count is a loop, and shield_command() runs in the loop pass of every control step.
constexpr uint8_t kMaskA[kShieldMotors] ROVER_PROGMEM = {1u << 2, 1u << 1, 1u << 5, 1u << 0};
constexpr uint8_t kMaskB[kShieldMotors] ROVER_PROGMEM = {1u << 3, 1u << 4, 1u << 7, 1u << 6};

uint8_t bit_of(uint8_t mask) {
  uint8_t bit = 0;
  while (mask > 1u) {
    mask = static_cast<uint8_t>(mask >> 1);
    ++bit;
  }
  return bit;
}
}  // namespace

uint8_t shield_bit_a(uint8_t m) { return m < kShieldMotors ? bit_of(util::flash_byte(&kMaskA[m])) : 0; }
uint8_t shield_bit_b(uint8_t m) { return m < kShieldMotors ? bit_of(util::flash_byte(&kMaskB[m])) : 0; }

uint8_t shield_set_inputs(uint8_t latch, uint8_t m, link::MotorDirection direction, bool inverted) {
  if (m >= kShieldMotors) return latch;
  const uint8_t a = util::flash_byte(&kMaskA[m]);
  const uint8_t b = util::flash_byte(&kMaskB[m]);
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
  uint8_t channel = 1;  // bit m of the layout masks
  for (uint8_t m = 0; m < kShieldMotors; ++m, channel = static_cast<uint8_t>(channel << 1)) {
    const app::MotorSide& s = (layout.left_mask & channel) != 0 ? left : right;
    c.latch = shield_set_inputs(c.latch, m, s.direction, (layout.invert_mask & channel) != 0);
    c.pwm[m] = shield_enable_pwm(s);
  }
  return c;
}

}  // namespace hal
}  // namespace rover
