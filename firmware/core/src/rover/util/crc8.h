// SPDX-License-Identifier: MIT
#pragma once
// CRC-8/SAE-J1850 (reveng catalogue name): poly 0x1D (x^8+x^4+x^3+x^2+1), init 0xFF, no reflection,
// xorout 0xFF, check("123456789") = 0x4B. 0x11D is primitive, so x has order 255: every 1- and 2-bit
// error is detected in codewords up to 255 bits (31 bytes incl. the CRC) and HD = 3 holds there.
// The often-quoted 0x07 and 0x2F (AUTOSAR) contain the factor (x+1): their HD = 4 ends at 127-bit
// codewords and beyond 16 bytes some 2-bit errors pass. Our frames are 21..30 bytes; docs/protocol.md.
// Bitwise, no table: 256 bytes of table would cost RAM on AVR (no PROGMEM in core), and a 30-byte
// frame takes ~30 us at 16 MHz this way.
#include <stddef.h>
#include <stdint.h>

namespace rover {
namespace util {

/// Initial register value (before the first byte).
constexpr uint8_t kCrc8Init = 0xFFu;
/// Value XORed into the register to give the CRC.
constexpr uint8_t kCrc8XorOut = 0xFFu;
/// Generator polynomial, normal (MSB-first) form without the x^8 term.
constexpr uint8_t kCrc8Poly = 0x1Du;

/// Feed one byte into a running register (start from kCrc8Init; finish with crc8_finish).
uint8_t crc8_update(uint8_t reg, uint8_t byte);
/// Final XOR of a running register.
constexpr uint8_t crc8_finish(uint8_t reg) { return static_cast<uint8_t>(reg ^ kCrc8XorOut); }
/// CRC-8/SAE-J1850 of len bytes at data (data may be null when len == 0).
uint8_t crc8(const uint8_t* data, size_t len);

}  // namespace util
}  // namespace rover
