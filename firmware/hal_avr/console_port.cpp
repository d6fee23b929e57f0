// SPDX-License-Identifier: MIT
#include "hal_avr/console_port.h"

#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/wdt.h>

namespace rover {
namespace hal {

ConsolePort console_port;

namespace {

constexpr uint8_t kRxSize = 32;  // powers of two: indices wrap with a mask
constexpr uint8_t kTxSize = 64;

struct Rings {
  volatile uint8_t rx_head{0};
  volatile uint8_t rx_tail{0};
  volatile uint8_t tx_head{0};
  volatile uint8_t tx_tail{0};
  volatile bool tx_active{false};  // a byte was written since the last flush() saw TXC
  volatile uint16_t lost{0};
  uint8_t rx[kRxSize];
  uint8_t tx[kTxSize];
} g_console;

inline void barrier() { __asm__ __volatile__("" ::: "memory"); }

uint8_t tx_used() { return static_cast<uint8_t>((g_console.tx_head - g_console.tx_tail) & (kTxSize - 1u)); }

}  // namespace

}  // namespace hal
}  // namespace rover

ISR(USART0_RX_vect) {
  using rover::hal::g_console;
  const bool overrun = (UCSR0A & _BV(DOR0)) != 0;
  const uint8_t b = UDR0;
  const uint8_t next = static_cast<uint8_t>((g_console.rx_head + 1u) & (rover::hal::kRxSize - 1u));
  if (overrun || next == g_console.rx_tail) ++g_console.lost;
  if (next == g_console.rx_tail) return;
  g_console.rx[g_console.rx_head] = b;
  rover::hal::barrier();
  g_console.rx_head = next;
}

ISR(USART0_UDRE_vect) {
  using rover::hal::g_console;
  if (g_console.tx_tail == g_console.tx_head) {
    UCSR0B &= static_cast<uint8_t>(~_BV(UDRIE0));
    return;
  }
  UCSR0A |= _BV(TXC0);  // writing 1 clears it: TXC then means "this byte and all before are out"
  UDR0 = g_console.tx[g_console.tx_tail];
  g_console.tx_tail = static_cast<uint8_t>((g_console.tx_tail + 1u) & (rover::hal::kTxSize - 1u));
}

namespace rover {
namespace hal {

void ConsolePort::begin(uint32_t baud) {
  UCSR0A = _BV(U2X0);
  const uint16_t ubrr = static_cast<uint16_t>((F_CPU / 4u / baud - 1u) / 2u);
  UBRR0H = static_cast<uint8_t>(ubrr >> 8);
  UBRR0L = static_cast<uint8_t>(ubrr);
  UCSR0C = _BV(UCSZ01) | _BV(UCSZ00);  // 8N1
  UCSR0B = _BV(RXEN0) | _BV(TXEN0) | _BV(RXCIE0);
}

int ConsolePort::available() const { return static_cast<uint8_t>((g_console.rx_head - g_console.rx_tail) & (kRxSize - 1u)); }

int ConsolePort::read() {
  const uint8_t t = g_console.rx_tail;
  if (t == g_console.rx_head) return -1;
  barrier();
  const uint8_t b = g_console.rx[t];
  barrier();
  g_console.rx_tail = static_cast<uint8_t>((t + 1u) & (kRxSize - 1u));
  return b;
}

int ConsolePort::availableForWrite() { return static_cast<int>(kTxSize - 1u - tx_used()); }

size_t ConsolePort::write(uint8_t b) {
  // Wait for room (the UDRE interrupt drains the ring; with interrupts off, drain it here).
  while (tx_used() >= kTxSize - 1u) {
    if ((SREG & _BV(SREG_I)) == 0 && (UCSR0A & _BV(UDRE0)) != 0) {
      UDR0 = g_console.tx[g_console.tx_tail];
      g_console.tx_tail = static_cast<uint8_t>((g_console.tx_tail + 1u) & (kTxSize - 1u));
    }
    wdt_reset();
  }
  g_console.tx[g_console.tx_head] = b;
  barrier();
  g_console.tx_head = static_cast<uint8_t>((g_console.tx_head + 1u) & (kTxSize - 1u));
  g_console.tx_active = true;
  UCSR0B |= _BV(UDRIE0);
  return 1;
}

void ConsolePort::flush() {
  if (!g_console.tx_active) return;
  while ((UCSR0B & _BV(UDRIE0)) != 0 || (UCSR0A & _BV(TXC0)) == 0) wdt_reset();
  g_console.tx_active = false;
}

uint16_t ConsolePort::lost() const {
  const uint8_t sreg = SREG;
  cli();
  const uint16_t n = g_console.lost;
  SREG = sreg;
  return n;
}

}  // namespace hal
}  // namespace rover
