// SPDX-License-Identifier: MIT
#include "rover/util/crc16.h"

#include "rover/util/flash.h"

namespace rover {
namespace util {
namespace {

// The register update for byte t is t(x) * x^16 mod g: a 256-entry table, computed by the
// compiler (C++14 constexpr) and kept in flash on the AVR (flash_u16: two LPM per lookup).
// ~18 cycles per byte on the ATmega2560 against 49 for the two nibble tables it replaces:
// ~0.1 ms less per control step (a frame decoded, a status encoded; bench/bench_avr.py).
struct ByteTable {
  uint16_t entry[256];
};

constexpr ByteTable make_byte_table() {
  ByteTable t{};
  for (uint16_t b = 0; b < 256u; ++b) {
    uint16_t reg = static_cast<uint16_t>(b << 8);
    for (uint8_t bit = 0; bit < 8u; ++bit) {
      reg = (reg & 0x8000u) != 0 ? static_cast<uint16_t>((reg << 1) ^ kCrc16Poly) : static_cast<uint16_t>(reg << 1);
    }
    t.entry[b] = reg;
  }
  return t;
}

constexpr ByteTable kTable ROVER_PROGMEM = make_byte_table();
static_assert(make_byte_table().entry[1] == kCrc16Poly, "x^16 mod g is the polynomial");

// One byte; shared by crc16_update() and the loop of crc16(), which avr-gcc -Os would otherwise
// turn into a call per byte.
inline uint16_t step(uint16_t reg, uint8_t byte) {
  const uint8_t t = static_cast<uint8_t>(static_cast<uint8_t>(reg >> 8) ^ byte);
  return static_cast<uint16_t>(static_cast<uint16_t>(reg << 8) ^ flash_u16(&kTable.entry[t]));
}

}  // namespace

uint16_t crc16_update(uint16_t reg, uint8_t byte) { return step(reg, byte); }

uint16_t crc16(const uint8_t* data, size_t len) {
  uint16_t reg = kCrc16Init;
  for (size_t i = 0; i < len; ++i) reg = step(reg, data[i]);
  return crc16_finish(reg);
}

}  // namespace util
}  // namespace rover
