// SPDX-License-Identifier: MIT
#include "hal_avr/twi.h"

#include <avr/interrupt.h>
#include <avr/io.h>
#include <util/delay.h>

namespace rover {
namespace hal {

namespace {

TwiEngine g_engine;
TwiWatch g_watch;
TwiSlaveMailbox* g_mailbox = nullptr;
volatile bool g_recover_requested = false;
uint16_t g_recoveries = 0;
BusRecovery g_last_recovery = BusRecovery::kBusFree;
bool g_stop_pending = false;
uint32_t g_stop_since_us = 0;

// A STOP that has not gone out after this long means SCL is held low [us].
constexpr uint32_t kStopStuckUs = 2000;

// ATmega2560: SCL = PD0 (D21), SDA = PD1 (D20). Open drain by switching the pin between output
// low and input with pull-up.
struct AvrBusPins {
  void scl_low() {
    PORTD &= static_cast<uint8_t>(~_BV(PD0));
    DDRD |= _BV(PD0);
  }
  void scl_release() {
    DDRD &= static_cast<uint8_t>(~_BV(PD0));
    PORTD |= _BV(PD0);
  }
  void sda_low() {
    PORTD &= static_cast<uint8_t>(~_BV(PD1));
    DDRD |= _BV(PD1);
  }
  void sda_release() {
    DDRD &= static_cast<uint8_t>(~_BV(PD1));
    PORTD |= _BV(PD1);
  }
  bool scl_high() const { return (PIND & _BV(PD0)) != 0; }
  bool sda_high() const { return (PIND & _BV(PD1)) != 0; }
  void wait() const { _delay_us(5); }
};

void start_next() {
  // Called with interrupts off. A new START must wait for the previous STOP to leave the bus.
  if ((TWCR & _BV(TWSTO)) != 0) return;
  const uint8_t twcr = g_engine.kick();
  if (twcr != 0) TWCR = twcr;
}

void recover() {
  TWCR = 0;  // the TWI lets go of the pins
  AvrBusPins pins;
  g_last_recovery = recover_i2c_bus(pins);
  ++g_recoveries;
  g_watch.restart();
  TWCR = g_engine.idle_twcr();
}

}  // namespace

ISR(TWI_vect) {
  const TwiStep s = g_engine.on_status(static_cast<uint8_t>(TWSR & 0xF8u), TWDR);
  if (s.load) TWDR = s.data;
  TWCR = s.twcr;
}

void twi_begin(uint32_t clock_hz, uint8_t slave_address, TwiSlaveMailbox* mailbox) {
  const uint8_t sreg = SREG;
  cli();
  TWCR = 0;
  PORTD |= _BV(PD0) | _BV(PD1);  // internal pull-ups (about 35 kOhm): enough for short wires only
  DDRD &= static_cast<uint8_t>(~(_BV(PD0) | _BV(PD1)));
  if (clock_hz < 10000u) clock_hz = 10000u;
  const uint32_t twbr = (F_CPU / clock_hz - 16u) / 2u;  // prescaler 1
  TWSR = 0;
  TWBR = static_cast<uint8_t>(twbr > 255u ? 255u : twbr);
  TwiWatchParams wp;
  wp.master_byte_us = static_cast<uint16_t>(2u * 9u * 1000000u / clock_hz);
  g_watch.set_params(wp);
  g_watch.restart();
  g_mailbox = slave_address != 0 ? mailbox : nullptr;
  TWAR = static_cast<uint8_t>(g_mailbox != nullptr ? (slave_address << 1) : 0u);
  g_engine.enable_slave(g_mailbox);
  TWCR = g_engine.idle_twcr();
  SREG = sreg;
}

bool twi_submit(TwiTransfer* t) {
  const uint8_t sreg = SREG;
  cli();
  const bool ok = g_engine.submit(t);
  if (ok) start_next();
  SREG = sreg;
  return ok;
}

void twi_request_recovery() { g_recover_requested = true; }

void twi_poll(uint32_t now_us) {
  const uint8_t sreg = SREG;
  cli();
  const TwiWatchAction action = g_watch.check(now_us, g_engine);
  if (action == TwiWatchAction::kAbortMaster) {
    TWCR = 0;
    g_engine.abort_current(TwiResult::kTimeout);
    g_recover_requested = true;
  } else if (action == TwiWatchAction::kResetSlave) {
    TWCR = 0;
    g_engine.reset_slave();
    TWCR = g_engine.idle_twcr();
  }
  // A STOP that never completes (SCL held low) would stall the queue without a transfer on the bus.
  if ((TWCR & _BV(TWSTO)) != 0) {
    if (!g_stop_pending) {
      g_stop_pending = true;
      g_stop_since_us = now_us;
    } else if (now_us - g_stop_since_us > kStopStuckUs) {
      g_recover_requested = true;
    }
  } else {
    g_stop_pending = false;
  }
  if (g_recover_requested && !g_engine.master_active() && !g_engine.slave_active()) {
    g_recover_requested = false;
    g_stop_pending = false;
    recover();  // at most ~200 us with interrupts off
  }
  start_next();
  SREG = sreg;
}

const TwiFrame* twi_slave_frame() {
  if (g_mailbox == nullptr) return nullptr;
  const uint8_t sreg = SREG;
  cli();
  const TwiFrame* f = g_mailbox->front();
  SREG = sreg;
  return f;
}

void twi_drop_slave_frame() {
  if (g_mailbox == nullptr) return;
  const uint8_t sreg = SREG;
  cli();
  g_mailbox->drop();
  SREG = sreg;
}

void twi_set_slave_reply(const uint8_t* data, uint8_t len) {
  const uint8_t sreg = SREG;
  cli();
  g_engine.set_slave_reply(data, len);
  SREG = sreg;
}

bool twi_slave_reply_busy(const uint8_t* data) {
  const uint8_t sreg = SREG;
  cli();
  const bool busy = g_engine.slave_reply_busy(data);
  SREG = sreg;
  return busy;
}

TwiCounters twi_counters() {
  const uint8_t sreg = SREG;
  cli();
  const TwiCounters c = g_engine.counters();
  SREG = sreg;
  return c;
}

uint16_t twi_recoveries() { return g_recoveries; }
BusRecovery twi_last_recovery() { return g_last_recovery; }
uint16_t twi_slave_dropped() { return g_mailbox != nullptr ? g_mailbox->dropped() : 0; }

}  // namespace hal
}  // namespace rover
