// SPDX-License-Identifier: MIT
#pragma once
// Adafruit motor shield v1 (L293D x2 + 74HC595; the seed's AFMotor library): which shift-register
// bit drives which L293D input, and how a side command (rover::app::MotorSide) becomes the latch
// byte and the four enable PWMs. Bit map of AFMotor.h: M1 A/B = 2/3, M2 = 1/4, M3 = 5/7, M4 = 0/6;
// forward = A high, B low. Brake on an L293D = both inputs equal with the enable on (the bridge
// shorts the motor through its low-side drivers); release = enable off (outputs high impedance,
// the motor coasts). AFMotor's RELEASE sets both inputs low but leaves the PWM, i.e. it brakes.
// Portable: the host tests check the bit map against AFMotor's table.
#include <stdint.h>

#include "rover/app/motor_board.h"
#include "rover/link/frames.h"

namespace rover {
namespace hal {

/// Number of motor channels on the shield (M1..M4).
constexpr uint8_t kShieldMotors = 4;

/// 74HC595 bit of input A / B of motor channel m (0 = M1 .. 3 = M4).
uint8_t shield_bit_a(uint8_t m);
uint8_t shield_bit_b(uint8_t m);

/// Which channel turns which wheel, and which run reversed (wired or mounted mirror-image).
struct ShieldLayout {
  /// Bit m set = channel M(m+1) drives the left side (default M1, M2 left; M3, M4 right).
  uint8_t left_mask{0x03};
  /// Bit m set = channel M(m+1) turns backward for "forward" (swap its A and B).
  uint8_t invert_mask{0x00};
};

/// Latch byte and enable duty of the four channels.
struct ShieldCommand {
  uint8_t latch{0};
  /// Enable PWM of M1..M4, 0..255.
  uint8_t pwm[kShieldMotors]{};
};

/// Set channel m's inputs for `direction` in a latch byte (kBrake and kRelease: both inputs low).
uint8_t shield_set_inputs(uint8_t latch, uint8_t m, link::MotorDirection direction, bool inverted);
/// Enable duty for a side command: pwm when driving, 255 for kBrake (bridge on, inputs equal),
/// 0 for kRelease.
uint8_t shield_enable_pwm(const app::MotorSide& side);
/// The whole shield for a left and a right command.
ShieldCommand shield_command(const app::MotorSide& left, const app::MotorSide& right,
                             const ShieldLayout& layout = ShieldLayout());
/// Everything off: latch 0, enables 0 (the boot and watchdog-reset state: motors coast).
inline ShieldCommand shield_released() { return ShieldCommand(); }

}  // namespace hal
}  // namespace rover
