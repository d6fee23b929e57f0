// SPDX-License-Identifier: MIT
// USART1, receive only: the GPS (uart.h). A file of its own, so that the motor board, which has no
// GPS, links neither this ring nor its interrupt.
#include "hal_avr/uart.h"
#include "hal_avr/uart_ring.h"

namespace rover {
namespace hal {
namespace {
uart_detail::Ring g_gps_rx;
volatile uint16_t g_gps_lost = 0;
}  // namespace
}  // namespace hal
}  // namespace rover

ISR(USART1_RX_vect) {
  const bool overrun = (UCSR1A & _BV(DOR1)) != 0;
  const uint8_t b = UDR1;
  if (overrun) ++rover::hal::g_gps_lost;
  rover::hal::uart_detail::rx_push(&rover::hal::g_gps_rx, b, &rover::hal::g_gps_lost);
}

namespace rover {
namespace hal {

void gps_uart_begin(uint32_t baud) {
  UCSR1A = _BV(U2X1);
  const uint16_t ubrr = uart_detail::ubrr_u2x(baud);
  UBRR1H = static_cast<uint8_t>(ubrr >> 8);
  UBRR1L = static_cast<uint8_t>(ubrr);
  UCSR1C = _BV(UCSZ11) | _BV(UCSZ10);  // 8N1
  UCSR1B = _BV(RXEN1) | _BV(RXCIE1);
}

uint8_t gps_uart_read(uint8_t* buf, uint8_t cap) { return uart_detail::ring_read(&g_gps_rx, buf, cap); }
uint16_t gps_uart_lost() { return uart_detail::read_counter(&g_gps_lost); }

}  // namespace hal
}  // namespace rover
