// SPDX-License-Identifier: MIT
#pragma once
// Two small interrupt-driven UARTs for fixed jobs, instead of the Arduino HardwareSerial objects
// (each carries a vtable, eight register pointers and 64 + 64 bytes of buffers: 157 bytes):
//   USART1, receive only: the GPS (its TX to RX1 = D19); 64-byte receive ring.
//   USART2: the UART variant of the board link (TX2 = D16, RX2 = D17); 64-byte rings both ways,
//   enough for a sensor frame and a GPS frame packet (33 + 24 bytes) queued in the same tick.
// 8N1, double speed (U2X): 115200 baud is 117647 (+2.1 %) on a 16 MHz board, the same as
// HardwareSerial, and 9600 is 9615 (+0.2 %). gps_uart.cpp and link_uart.cpp implement the two
// (separate files, so a board links only the ring and interrupt it uses).
#include <stdint.h>

namespace rover {
namespace hal {

/// Start USART1 at baud, receiver only.
void gps_uart_begin(uint32_t baud);
/// Move up to cap received bytes into buf; returns how many.
uint8_t gps_uart_read(uint8_t* buf, uint8_t cap);
/// Bytes lost because the ring was full or the hardware overran (since boot).
uint16_t gps_uart_lost();

/// Start USART2 at baud, both directions.
void link_uart_begin(uint32_t baud);
/// Move up to cap received bytes into buf; returns how many.
uint8_t link_uart_read(uint8_t* buf, uint8_t cap);
/// Queue len bytes for sending, all or nothing (false: not enough room, nothing queued).
bool link_uart_write(const uint8_t* data, uint8_t len);
/// Received bytes lost (since boot).
uint16_t link_uart_lost();

}  // namespace hal
}  // namespace rover
