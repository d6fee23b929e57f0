// SPDX-License-Identifier: MIT
#include "sd_protocol.h"

namespace rover {
namespace sd {

uint8_t sd_crc7(const uint8_t* data, size_t len) {
  // Bitwise: the command frames are 5 bytes, a table would cost 256 bytes of flash for nothing.
  uint8_t crc = 0;
  for (size_t i = 0; i < len; ++i) {
    uint8_t byte = data[i];
    for (uint8_t bit = 0; bit < 8; ++bit) {
      crc = static_cast<uint8_t>(crc << 1);
      if (((byte ^ crc) & 0x80u) != 0) crc ^= 0x09u;
      byte = static_cast<uint8_t>(byte << 1);
    }
  }
  return static_cast<uint8_t>(crc & 0x7Fu);
}

uint16_t sd_crc16(const uint8_t* data, size_t len) { return sd_crc16_update(0, data, len); }

uint16_t sd_crc16_update(uint16_t crc, const uint8_t* data, size_t len) {
  // Byte-wise shift form of CRC-CCITT without a table (Dallas/Maxim trick): ~20 cycles per byte.
  for (size_t i = 0; i < len; ++i) {
    crc = static_cast<uint16_t>((crc >> 8) | (crc << 8));
    crc ^= data[i];
    crc ^= static_cast<uint16_t>((crc & 0xFFu) >> 4);
    crc ^= static_cast<uint16_t>(crc << 12);
    crc ^= static_cast<uint16_t>((crc & 0xFFu) << 5);
  }
  return crc;
}

void sd_command_frame(uint8_t cmd, uint32_t arg, uint8_t* frame) {
  frame[0] = static_cast<uint8_t>(0x40u | (cmd & 0x3Fu));
  frame[1] = static_cast<uint8_t>(arg >> 24);
  frame[2] = static_cast<uint8_t>(arg >> 16);
  frame[3] = static_cast<uint8_t>(arg >> 8);
  frame[4] = static_cast<uint8_t>(arg);
  frame[5] = static_cast<uint8_t>((sd_crc7(frame, 5) << 1) | 0x01u);
}
}  // namespace sd
}  // namespace rover
