// SPDX-License-Identifier: MIT
#pragma once
// ATmega2560 hardware SPI for the SD card, by register (no SPI library): SCK D52 (PB1), MOSI D51
// (PB2), MISO D50 (PB3), CS D53 (PB0, the SS pin, which must be an output for master mode anyway).
// Mode 0, MSB first. Slow = F_CPU/128 (125 kHz at 16 MHz, <= 400 kHz as SD init requires); fast =
// F_CPU/fast_divider. select() re-applies this port's clock so another SPI user cannot leave a
// wrong mode behind. Implements the Spi port of sd_card.h.
#include <Arduino.h>
#include <avr/io.h>
#include <stdint.h>

namespace rover {
namespace sd {

class AvrSpi {
 public:
  /// fast_divider: 2 (8 MHz at 16 MHz, default), 4, 8 or 16 (long wires, slow level shifters).
  explicit AvrSpi(uint8_t fast_divider = 2) : _fast_divider(fast_divider) {}

  /// CS high and output, SCK/MOSI outputs, MISO input with pull-up (no card then reads 0xFF).
  void begin() {
    PORTB |= _BV(PB0);
    DDRB |= _BV(DDB0) | _BV(DDB1) | _BV(DDB2);
    DDRB &= static_cast<uint8_t>(~_BV(DDB3));
    PORTB |= _BV(PB3);
    set_slow();
  }
  /// F_CPU / 128.
  void set_slow() {
    _spcr = _BV(SPE) | _BV(MSTR) | _BV(SPR1) | _BV(SPR0);
    _spsr = 0;
    apply();
  }
  /// F_CPU / fast_divider.
  void set_fast() {
    switch (_fast_divider) {
      case 4: _spcr = _BV(SPE) | _BV(MSTR); _spsr = 0; break;
      case 8: _spcr = _BV(SPE) | _BV(MSTR) | _BV(SPR0); _spsr = _BV(SPI2X); break;
      case 16: _spcr = _BV(SPE) | _BV(MSTR) | _BV(SPR0); _spsr = 0; break;
      default: _spcr = _BV(SPE) | _BV(MSTR); _spsr = _BV(SPI2X); break;
    }
    apply();
  }
  /// CS low (D53).
  void select() {
    apply();
    PORTB &= static_cast<uint8_t>(~_BV(PB0));
  }
  /// CS high.
  void deselect() { PORTB |= _BV(PB0); }
  /// One byte out and in.
  uint8_t transfer(uint8_t out) {
    SPDR = out;
    while ((SPSR & _BV(SPIF)) == 0) {
    }
    return SPDR;
  }
  /// n bytes out; the next byte is fetched while the current one shifts (a block in ~0.6 ms at
  /// 8 MHz instead of ~0.9 ms).
  void send(const uint8_t* src, uint16_t n) {
    if (n == 0) return;
    const uint8_t* const end = src + n;
    SPDR = *src++;
    while (src != end) {
      const uint8_t b = *src++;
      while ((SPSR & _BV(SPIF)) == 0) {
      }
      SPDR = b;
    }
    while ((SPSR & _BV(SPIF)) == 0) {
    }
  }
  /// n bytes in (0xFF out); the next byte is started before the last one is stored.
  void receive(uint8_t* dst, uint16_t n) {
    if (n == 0) return;
    SPDR = 0xFF;
    for (uint16_t i = 0; i + 1u < n; ++i) {
      while ((SPSR & _BV(SPIF)) == 0) {
      }
      const uint8_t b = SPDR;
      SPDR = 0xFF;
      dst[i] = b;
    }
    while ((SPSR & _BV(SPIF)) == 0) {
    }
    dst[n - 1u] = SPDR;
  }
  /// Arduino millis() (timer 0 interrupt).
  uint32_t now_ms() { return millis(); }

 private:
  void apply() {
    SPCR = _spcr;
    SPSR = _spsr;
  }

  uint8_t _fast_divider;
  uint8_t _spcr{0};
  uint8_t _spsr{0};
};

}  // namespace sd
}  // namespace rover
