// SPDX-License-Identifier: MIT
#include "hal_avr/motor_shield.h"

#include <Arduino.h>
#include <avr/interrupt.h>
#include <avr/io.h>

#include "hal_avr/board_pins.h"

namespace rover {
namespace hal {

namespace {
// The shield is rewritten in the loop pass of a control step, the longest one, so its pins are
// driven through their registers (named here once, tied to board_pins.h by these asserts) rather
// than through digitalWrite()/analogWrite() and their pin-table lookups.
static_assert(pins::kShieldLatch == 12 && pins::kShieldClock == 4 && pins::kShieldData == 8,
              "shift_out_latch() drives latch PB6, clock PG5, data PH5");
static_assert(pins::kShieldPwmM1 == 11 && pins::kShieldPwmM2 == 3 && pins::kShieldPwmM3 == 6 &&
                  pins::kShieldPwmM4 == 5,
              "with_enable() maps M1..M4 to OC1A/PB5, OC3C/PE5, OC4A/PH3, OC3A/PE3");

ShieldLayout g_layout;
ShieldCommand g_state;
bool g_started = false;
// The sides g_state was computed from; false while g_state is not a shield_command() of them.
bool g_sides_valid = false;
app::MotorSide g_left;
app::MotorSide g_right;

bool same(const app::MotorSide& a, const app::MotorSide& b) { return a.pwm == b.pwm && a.direction == b.direction; }

// Calls f(TCCRnA, COMnx1 mask, OCRnx, PORT, DDR, pin mask) for the enable pin of channel m.
template <class F>
__attribute__((always_inline)) inline void with_enable(uint8_t m, F f) {
  switch (m) {
    case 0:
      f(TCCR1A, _BV(COM1A1), OCR1A, PORTB, DDRB, _BV(PB5));
      break;
    case 1:
      f(TCCR3A, _BV(COM3C1), OCR3C, PORTE, DDRE, _BV(PE5));
      break;
    case 2:
      f(TCCR4A, _BV(COM4A1), OCR4A, PORTH, DDRH, _BV(PH3));
      break;
    case 3:
      f(TCCR3A, _BV(COM3A1), OCR3A, PORTE, DDRE, _BV(PE3));
      break;
    default:
      break;
  }
}

// Channel m's enable as analogWrite() leaves it (0 and 255: the timer lets go of the pin, which is
// driven low / high; else the timer drives it at that duty). The pin is an output from
// shield_begin() on, so analogWrite()'s pinMode() on every call is not repeated.
void set_enable(uint8_t m, uint8_t duty) {
  with_enable(m, [duty](volatile uint8_t& tccr, uint8_t com, volatile uint16_t& ocr, volatile uint8_t& port,
                        volatile uint8_t&, uint8_t bit) __attribute__((always_inline)) {
    const uint8_t sreg = SREG;
    cli();  // PORTE/PORTH and TCCR3A are shared with other pins: keep the read-modify-writes whole
    if (duty == 0 || duty == 255) {
      tccr &= static_cast<uint8_t>(~com);
      if (duty == 0) {
        port &= static_cast<uint8_t>(~bit);
      } else {
        port |= bit;
      }
    } else {
      tccr |= com;
      ocr = duty;
    }
    SREG = sreg;
  });
}

void shift_out_latch(uint8_t value) {
  const uint8_t sreg = SREG;
  cli();  // PORTH/PORTG are shared with other pins: keep the read-modify-writes whole
  PORTB &= static_cast<uint8_t>(~_BV(PB6));
  for (uint8_t bit = 0x80u; bit != 0; bit = static_cast<uint8_t>(bit >> 1)) {
    PORTG &= static_cast<uint8_t>(~_BV(PG5));
    if ((value & bit) != 0) {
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
    if (force || c.pwm[m] < g_state.pwm[m]) set_enable(m, c.pwm[m]);
  }
  if (force || c.latch != g_state.latch) shift_out_latch(c.latch);
  for (uint8_t m = 0; m < kShieldMotors; ++m) {
    if (force || c.pwm[m] > g_state.pwm[m]) set_enable(m, c.pwm[m]);
  }
  g_state = c;
}
}  // namespace

void shield_begin(const ShieldLayout& layout) {
  g_layout = layout;
  for (uint8_t m = 0; m < kShieldMotors; ++m) {
    set_enable(m, 0);  // low before it becomes an output
    with_enable(m, [](volatile uint8_t&, uint8_t, volatile uint16_t&, volatile uint8_t&, volatile uint8_t& ddr,
                      uint8_t bit) {
      const uint8_t sreg = SREG;
      cli();
      ddr |= bit;
      SREG = sreg;
    });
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
  g_sides_valid = false;
  g_started = true;
}

void shield_write(const app::MotorSide& left, const app::MotorSide& right) {
  if (!g_started) return;
  // Every loop pass writes the board's last command; it changes at most once per control step.
  if (g_sides_valid && same(left, g_left) && same(right, g_right)) return;
  apply(shield_command(left, right, g_layout), false);
  g_left = left;
  g_right = right;
  g_sides_valid = true;
}

void shield_release() {
  if (!g_started) return;
  apply(shield_released(), false);
  g_sides_valid = false;
}

const ShieldCommand& shield_state() { return g_state; }

}  // namespace hal
}  // namespace rover
