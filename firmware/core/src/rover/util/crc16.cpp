// SPDX-License-Identifier: MIT
#include "rover/util/crc16.h"

#include "rover/util/flash.h"

namespace rover {
namespace util {
namespace {

// The register update for byte t is t(x) * x^16 mod g, linear in t, so it splits into the
// contributions of t's two nibbles: kLow[n] = n(x) * x^16 mod g, kHigh[n] = n(x) * x^20 mod g.
// In flash on the AVR (two LPM per lookup, no call: flash_u16).
constexpr uint16_t kLow[16] ROVER_PROGMEM = {0x0000u, 0xC107u, 0x4309u, 0x820Eu, 0x8612u, 0x4715u, 0xC51Bu, 0x041Cu,
                                             0xCD23u, 0x0C24u, 0x8E2Au, 0x4F2Du, 0x4B31u, 0x8A36u, 0x0838u, 0xC93Fu};
constexpr uint16_t kHigh[16] ROVER_PROGMEM = {0x0000u, 0x5B41u, 0xB682u, 0xEDC3u, 0xAC03u, 0xF742u, 0x1A81u, 0x41C0u,
                                              0x9901u, 0xC240u, 0x2F83u, 0x74C2u, 0x3502u, 0x6E43u, 0x8380u, 0xD8C1u};

// One byte; shared by crc16_update() and the loop of crc16(), which avr-gcc -Os would otherwise
// turn into a call per byte (+14 cycles per byte).
inline uint16_t step(uint16_t reg, uint8_t byte) {
  const uint8_t t = static_cast<uint8_t>(static_cast<uint8_t>(reg >> 8) ^ byte);
  // uint8_t shift + mask lets avr-gcc use `swap; andi` instead of a 4-step shift loop.
  const uint8_t hi = static_cast<uint8_t>(static_cast<uint8_t>(t >> 4) & 0x0Fu);
  const uint8_t lo = static_cast<uint8_t>(t & 0x0Fu);
  return static_cast<uint16_t>(static_cast<uint16_t>(reg << 8) ^ flash_u16(&kHigh[hi]) ^ flash_u16(&kLow[lo]));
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
