// SPDX-License-Identifier: MIT
#pragma once
// Internal to gps_uart.cpp / link_uart.cpp: the byte ring shared by the two small UART drivers.
#include <avr/interrupt.h>
#include <avr/io.h>
#include <stdint.h>

namespace rover {
namespace hal {
namespace uart_detail {

constexpr uint8_t kRing = 64;  // power of two: indices wrap with a mask
constexpr uint8_t kMask = kRing - 1;

struct Ring {
  volatile uint8_t head{0};  // next write
  volatile uint8_t tail{0};  // next read
  uint8_t bytes[kRing];
  uint8_t used() const { return static_cast<uint8_t>((head - tail) & kMask); }
};

// Keeps the compiler from moving ring accesses across the index update that publishes them.
inline void barrier() { __asm__ __volatile__("" ::: "memory"); }

inline uint16_t ubrr_u2x(uint32_t baud) { return static_cast<uint16_t>((F_CPU / 4u / baud - 1u) / 2u); }

// Ring of one producer and one consumer: each side only moves its own index, and an 8-bit index
// is read and written atomically, so neither side needs to mask interrupts.
inline void rx_push(Ring* r, uint8_t b, volatile uint16_t* lost) {
  const uint8_t next = static_cast<uint8_t>((r->head + 1u) & kMask);
  if (next == r->tail) {
    ++*lost;
    return;
  }
  r->bytes[r->head] = b;
  barrier();
  r->head = next;
}

inline uint8_t ring_read(Ring* r, uint8_t* buf, uint8_t cap) {
  uint8_t n = 0;
  uint8_t t = r->tail;
  const uint8_t h = r->head;
  barrier();
  while (n < cap && t != h) {
    buf[n++] = r->bytes[t];
    t = static_cast<uint8_t>((t + 1u) & kMask);
  }
  barrier();
  r->tail = t;
  return n;
}

inline uint16_t read_counter(volatile uint16_t* c) {
  const uint8_t sreg = SREG;
  cli();
  const uint16_t v = *c;
  SREG = sreg;
  return v;
}

}  // namespace uart_detail
}  // namespace hal
}  // namespace rover
