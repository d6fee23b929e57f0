// SPDX-License-Identifier: MIT
#include "hal_avr/encoders.h"

#include <Arduino.h>
#include <avr/interrupt.h>
#include <avr/io.h>

#include "rover/sensing/encoder_speed.h"

namespace rover {
namespace hal {

namespace {
sensing::EncoderEdgeQueue g_left;
sensing::EncoderEdgeQueue g_right;

// Pop the oldest edge if it is not later than now_us, with interrupts off (a few dozen cycles,
// so the ISRs wait at most that).
bool pop_until(sensing::EncoderEdgeQueue* q, uint32_t now_us, uint32_t* t) {
  const uint8_t sreg = SREG;
  cli();
  const bool ok = !q->empty() && static_cast<int32_t>(q->at(0) - now_us) <= 0 && q->pop(t);
  SREG = sreg;
  return ok;
}

uint16_t dropped(const sensing::EncoderEdgeQueue& q) {
  const uint8_t sreg = SREG;
  cli();
  const uint16_t n = q.dropped();
  SREG = sreg;
  return n;
}
}  // namespace

}  // namespace hal
}  // namespace rover

ISR(INT4_vect) { rover::hal::g_left.push(micros()); }
ISR(INT5_vect) { rover::hal::g_right.push(micros()); }

namespace rover {
namespace hal {

void encoders_begin() {
  // D2 = PE4, D3 = PE5: inputs with pull-ups (the FC-02's comparator output has its own pull-up).
  DDRE &= static_cast<uint8_t>(~(_BV(PE4) | _BV(PE5)));
  PORTE |= _BV(PE4) | _BV(PE5);
  const uint8_t sreg = SREG;
  cli();
  // ISCn1:ISCn0 = 01: any logical change (both edges, seed I.B.3).
  EICRB =
      static_cast<uint8_t>((EICRB & ~(_BV(ISC41) | _BV(ISC40) | _BV(ISC51) | _BV(ISC50))) | _BV(ISC40) | _BV(ISC50));
  EIFR = _BV(INTF4) | _BV(INTF5);
  EIMSK |= _BV(INT4) | _BV(INT5);
  SREG = sreg;
}

void encoders_drain(uint32_t now_us, app::SensorInputs* in) {
  uint32_t t = 0;
  while (in->edges_left_count < app::SensorInputs::kMaxEdges && pop_until(&g_left, now_us, &t)) in->add_edge_left(t);
  while (in->edges_right_count < app::SensorInputs::kMaxEdges && pop_until(&g_right, now_us, &t)) {
    in->add_edge_right(t);
  }
}

uint16_t encoder_dropped_left() { return dropped(g_left); }
uint16_t encoder_dropped_right() { return dropped(g_right); }

}  // namespace hal
}  // namespace rover
