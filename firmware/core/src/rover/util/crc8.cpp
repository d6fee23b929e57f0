// SPDX-License-Identifier: MIT
#include "rover/util/crc8.h"

namespace rover {
namespace util {

uint8_t crc8_update(uint8_t reg, uint8_t byte) {
  reg = static_cast<uint8_t>(reg ^ byte);
  for (uint8_t bit = 0; bit < 8; ++bit) {
    const bool msb = (reg & 0x80u) != 0;
    reg = static_cast<uint8_t>(reg << 1);
    if (msb) reg = static_cast<uint8_t>(reg ^ kCrc8Poly);
  }
  return reg;
}

uint8_t crc8(const uint8_t* data, size_t len) {
  uint8_t reg = kCrc8Init;
  for (size_t i = 0; i < len; ++i) reg = crc8_update(reg, data[i]);
  return crc8_finish(reg);
}

}  // namespace util
}  // namespace rover
