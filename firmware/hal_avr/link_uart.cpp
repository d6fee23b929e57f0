// SPDX-License-Identifier: MIT
// USART2: the UART variant of the board link (uart.h).
#include "hal_avr/uart.h"
#include "hal_avr/uart_ring.h"

namespace rover {
namespace hal {
namespace {
uart_detail::Ring g_link_rx;
uart_detail::Ring g_link_tx;
volatile uint16_t g_link_lost = 0;
}  // namespace
}  // namespace hal
}  // namespace rover

ISR(USART2_RX_vect) {
  const bool overrun = (UCSR2A & _BV(DOR2)) != 0;
  const uint8_t b = UDR2;
  if (overrun) ++rover::hal::g_link_lost;
  rover::hal::uart_detail::rx_push(&rover::hal::g_link_rx, b, &rover::hal::g_link_lost);
}

ISR(USART2_UDRE_vect) {
  rover::hal::uart_detail::Ring& r = rover::hal::g_link_tx;
  if (r.tail == r.head) {
    UCSR2B &= static_cast<uint8_t>(~_BV(UDRIE2));  // nothing left: stop the interrupt
    return;
  }
  UDR2 = r.bytes[r.tail];
  r.tail = static_cast<uint8_t>((r.tail + 1u) & rover::hal::uart_detail::kMask);
}

namespace rover {
namespace hal {

void link_uart_begin(uint32_t baud) {
  UCSR2A = _BV(U2X2);
  const uint16_t ubrr = uart_detail::ubrr_u2x(baud);
  UBRR2H = static_cast<uint8_t>(ubrr >> 8);
  UBRR2L = static_cast<uint8_t>(ubrr);
  UCSR2C = _BV(UCSZ21) | _BV(UCSZ20);  // 8N1
  UCSR2B = _BV(RXEN2) | _BV(TXEN2) | _BV(RXCIE2);
}

uint8_t link_uart_read(uint8_t* buf, uint8_t cap) { return uart_detail::ring_read(&g_link_rx, buf, cap); }

bool link_uart_write(const uint8_t* data, uint8_t len) {
  uart_detail::Ring& r = g_link_tx;
  // One slot stays empty to tell a full ring from an empty one.
  if (len > static_cast<uint8_t>(uart_detail::kRing - 1u - r.used())) return false;
  uint8_t h = r.head;
  for (uint8_t i = 0; i < len; ++i) {
    r.bytes[h] = data[i];
    h = static_cast<uint8_t>((h + 1u) & uart_detail::kMask);
  }
  uart_detail::barrier();
  r.head = h;
  UCSR2B |= _BV(UDRIE2);  // the data register empty interrupt sends them
  return true;
}

uint16_t link_uart_lost() { return uart_detail::read_counter(&g_link_lost); }

}  // namespace hal
}  // namespace rover
