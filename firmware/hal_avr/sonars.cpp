// SPDX-License-Identifier: MIT
#include "hal_avr/sonars.h"

#include <Arduino.h>
#include <avr/interrupt.h>
#include <avr/io.h>

#include "hal_avr/board_pins.h"

namespace rover {
namespace hal {

namespace {
EchoTimer g_echo;
volatile uint8_t g_armed_mask = 0;  // PK bit of the armed sonar's echo (0 = none)
uint8_t g_armed_id = 0;
bool g_have_armed = false;
uint32_t g_measurements = 0;
uint32_t g_no_pulse = 0;

// Trigger pins: PA0, PA2, PA4 (D22, D24, D26).
constexpr uint8_t kTrigBits[sensing::kSonarCount] = {_BV(PA0), _BV(PA2), _BV(PA4)};

void report(uint32_t now_us, app::SensorInputs* in) {
  uint32_t echo_us = 0;
  const uint8_t sreg = SREG;
  cli();
  const bool done = g_echo.poll(now_us, &echo_us);
  if (done) {
    g_armed_mask = 0;
    PCMSK2 = 0;
  }
  SREG = sreg;
  if (!done) return;
  g_have_armed = false;
  ++g_measurements;
  if (echo_us == 0) ++g_no_pulse;
  if (in != nullptr) {
    in->echo_us[g_armed_id] = echo_us;
    in->echo_fresh[g_armed_id] = true;
  }
}
}  // namespace

}  // namespace hal
}  // namespace rover

ISR(PCINT2_vect) {
  const uint32_t t = micros();
  const uint8_t mask = rover::hal::g_armed_mask;
  if (mask != 0) rover::hal::g_echo.on_edge((PINK & mask) != 0, t);
}

namespace rover {
namespace hal {

void sonars_begin(const EchoTimerParams& params) {
  g_echo = EchoTimer(params);
  PORTA &= static_cast<uint8_t>(~(kTrigBits[0] | kTrigBits[1] | kTrigBits[2]));
  DDRA |= static_cast<uint8_t>(kTrigBits[0] | kTrigBits[1] | kTrigBits[2]);
  const uint8_t echo_bits =
      static_cast<uint8_t>(_BV(pins::kSonarEchoBit[0]) | _BV(pins::kSonarEchoBit[1]) | _BV(pins::kSonarEchoBit[2]));
  DDRK &= static_cast<uint8_t>(~echo_bits);
  PORTK |= echo_bits;
  const uint8_t sreg = SREG;
  cli();
  PCMSK2 = 0;
  PCIFR = _BV(PCIF2);
  PCICR |= _BV(PCIE2);
  SREG = sreg;
}

void sonars_fire(sensing::SonarId id, uint32_t now_us) {
  const uint8_t k = static_cast<uint8_t>(id);
  if (k >= sensing::kSonarCount) return;
  if (g_have_armed) {
    // The previous one has not finished: its slot in this tick's inputs is already past, so it is
    // dropped (the board's schedule leaves 40 ms per sonar, more than a measurement takes).
    const uint8_t sreg = SREG;
    cli();
    g_armed_mask = 0;
    PCMSK2 = 0;
    SREG = sreg;
    g_have_armed = false;
  }
  const uint8_t bit = kTrigBits[k];
  PORTA |= bit;
  delayMicroseconds(12);  // HC-SR04: at least 10 us; delayMicroseconds(10) gives ~9 us at 16 MHz
  PORTA &= static_cast<uint8_t>(~bit);
  const uint8_t echo_mask = static_cast<uint8_t>(_BV(pins::kSonarEchoBit[k]));
  const uint8_t sreg = SREG;
  cli();
  g_echo.arm(now_us);
  g_armed_mask = echo_mask;
  PCIFR = _BV(PCIF2);
  PCMSK2 = echo_mask;
  SREG = sreg;
  g_armed_id = k;
  g_have_armed = true;
}

void sonars_service(uint32_t now_us, app::SensorInputs* in) {
  if (g_have_armed) report(now_us, in);
}

uint32_t sonars_measurements() { return g_measurements; }
uint32_t sonars_no_pulse() { return g_no_pulse; }

}  // namespace hal
}  // namespace rover
