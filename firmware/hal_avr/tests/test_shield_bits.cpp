// SPDX-License-Identifier: MIT
// The motor shield's 74HC595 bit map (AFMotor.h) and side commands -> latch byte + PWMs.
#include <gtest/gtest.h>

#include "hal_avr/shield_bits.h"

using namespace rover::hal;
using rover::app::MotorSide;
using rover::link::MotorDirection;

namespace {
MotorSide side(MotorDirection d, uint8_t pwm) {
  MotorSide s;
  s.direction = d;
  s.pwm = pwm;
  return s;
}
}  // namespace

TEST(ShieldBits, MatchesTheAfMotorTable) {
  // AFMotor.h: MOTOR1_A 2, MOTOR1_B 3, MOTOR2_A 1, MOTOR2_B 4, MOTOR3_A 5, MOTOR3_B 7, MOTOR4_A 0, MOTOR4_B 6.
  const uint8_t a[4] = {2, 1, 5, 0};
  const uint8_t b[4] = {3, 4, 7, 6};
  uint8_t all = 0;
  for (uint8_t m = 0; m < kShieldMotors; ++m) {
    EXPECT_EQ(shield_bit_a(m), a[m]);
    EXPECT_EQ(shield_bit_b(m), b[m]);
    EXPECT_EQ(shield_set_inputs(0, m, MotorDirection::kForward, false), 1u << a[m]);
    EXPECT_EQ(shield_set_inputs(0, m, MotorDirection::kBackward, false), 1u << b[m]);
    EXPECT_EQ(shield_set_inputs(0xFF, m, MotorDirection::kBrake, false), 0xFF & ~((1u << a[m]) | (1u << b[m])));
    all = static_cast<uint8_t>(all | (1u << a[m]) | (1u << b[m]));
  }
  EXPECT_EQ(all, 0xFF) << "the eight bits drive the eight L293D inputs";
}

TEST(ShieldBits, SidesDriveTheirTwoChannelsWithBrakeAndRelease) {
  const ShieldCommand c = shield_command(side(MotorDirection::kForward, 120), side(MotorDirection::kBackward, 80));
  EXPECT_EQ(c.latch, (1u << 2) | (1u << 1) | (1u << 7) | (1u << 6));  // M1, M2 forward; M3, M4 backward
  EXPECT_EQ(c.pwm[0], 120);
  EXPECT_EQ(c.pwm[1], 120);
  EXPECT_EQ(c.pwm[2], 80);
  EXPECT_EQ(c.pwm[3], 80);
  const ShieldCommand brake = shield_command(side(MotorDirection::kBrake, 0), side(MotorDirection::kRelease, 200));
  EXPECT_EQ(brake.latch, 0) << "inputs equal (low) for both";
  EXPECT_EQ(brake.pwm[0], 255) << "brake: bridge enabled, motor shorted";
  EXPECT_EQ(brake.pwm[2], 0) << "release: bridge off, motor coasts";
  const ShieldCommand off = shield_released();
  EXPECT_EQ(off.latch, 0);
  for (uint8_t m = 0; m < kShieldMotors; ++m) EXPECT_EQ(off.pwm[m], 0);
}

TEST(ShieldBits, LayoutPicksTheChannelsAndInvertsReversedMotors) {
  ShieldLayout layout;
  layout.left_mask = 0x05;    // M1, M3 left
  layout.invert_mask = 0x02;  // M2 wired backwards
  const ShieldCommand c =
      shield_command(side(MotorDirection::kForward, 10), side(MotorDirection::kForward, 20), layout);
  EXPECT_EQ(c.pwm[0], 10);
  EXPECT_EQ(c.pwm[2], 10);
  EXPECT_EQ(c.pwm[1], 20);
  EXPECT_EQ(c.pwm[3], 20);
  EXPECT_EQ(c.latch, (1u << 2) | (1u << 4) | (1u << 5) | (1u << 0)) << "M2 turns with B high";
}
