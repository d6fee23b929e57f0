// SPDX-License-Identifier: MIT
#include "hal_avr/motor_shield.h"

#include <Arduino.h>
#include <avr/interrupt.h>
#include <avr/io.h>

#include "hal_avr/board_pins.h"

namespace rover {
namespace hal {

namespace {
ShieldLayout g_layout;
ShieldCommand g_state;
bool g_started = false;

// Latch D12 = PB6, clock D4 = PG5, data D8 = PH5, enable D7 = PH4.
void shift_out_latch(uint8_t value) {
  const uint8_t sreg = SREG;
  cli();  // PORTH/PORTG are shared with other pins: keep the read-modify-writes whole
  PORTB &= static_cast<uint8_t>(~_BV(PB6));
  for (uint8_t i = 0; i < 8; ++i) {
    PORTG &= static_cast<uint8_t>(~_BV(PG5));
    if ((value & static_cast<uint8_t>(0x80u >> i)) != 0) {
      PORTH |= _BV(PH5);
    } else {
      PORTH &= static_cast<uint8_t>(~_BV(PH5));
    }
    PORTG |= _BV(PG5);  // the 74HC595 shifts on the rising edge, MSB first (AFMotor latch_tx)
  }
  PORTB |= _BV(PB6);  // storage register takes the byte on the latch's rising edge
  SREG = sreg;
}

void apply(const ShieldCommand& c, bool force) {
  // Release before reversing: new inputs with the old PWM would short-brake for a moment only,
  // but PWM first down, then inputs, then PWM up never drives a motor the wrong way.
  for (uint8_t m = 0; m < kShieldMotors; ++m) {
    if (force || c.pwm[m] < g_state.pwm[m]) analogWrite(pins::kShieldPwm[m], c.pwm[m]);
  }
  if (force || c.latch != g_state.latch) shift_out_latch(c.latch);
  for (uint8_t m = 0; m < kShieldMotors; ++m) {
    if (force || c.pwm[m] > g_state.pwm[m]) analogWrite(pins::kShieldPwm[m], c.pwm[m]);
  }
  g_state = c;
}
}  // namespace

void shield_begin(const ShieldLayout& layout) {
  g_layout = layout;
  for (uint8_t m = 0; m < kShieldMotors; ++m) {
    digitalWrite(pins::kShieldPwm[m], LOW);
    pinMode(pins::kShieldPwm[m], OUTPUT);
  }
  // 74HC595 pins: outputs, the register cleared before its outputs are enabled.
  digitalWrite(pins::kShieldEnable, HIGH);  // OE high: 74HC595 outputs off
  pinMode(pins::kShieldEnable, OUTPUT);
  pinMode(pins::kShieldLatch, OUTPUT);
  pinMode(pins::kShieldClock, OUTPUT);
  pinMode(pins::kShieldData, OUTPUT);
  shift_out_latch(0);
  digitalWrite(pins::kShieldEnable, LOW);
  g_state = shield_released();
  apply(g_state, true);
  g_started = true;
}

void shield_write(const app::MotorSide& left, const app::MotorSide& right) {
  if (!g_started) return;
  apply(shield_command(left, right, g_layout), false);
}

void shield_release() {
  if (!g_started) return;
  apply(shield_released(), false);
}

const ShieldCommand& shield_state() { return g_state; }

}  // namespace hal
}  // namespace rover
