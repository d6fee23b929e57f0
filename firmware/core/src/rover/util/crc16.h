// SPDX-License-Identifier: MIT
#pragma once
// CRC-16 of the board-to-board frames: poly 0xC107 (x^16+x^15+x^14+x^8+x^2+x+1), init 0xFFFF,
// no reflection, xorout 0x0000, check("123456789") = 0x8CB7; sent MSB first after the data.
// Why this polynomial: it is one of the 16 degree-16 factors of (x^257+1)/(x+1) (the family of
// Koopman's 0xAC9A = CRC-16/OPENSAFETY-A 0x5935). x has order 257 there, and these are the only
// 16-bit polynomials that keep Hamming distance 5 up to 257-bit codewords: every 1..4-bit error
// and every burst up to 16 bits is detected in any frame that fits the 32-byte Wire buffer.
// (0x1021, 0x8BB7, 0xC867 stay at HD 4 here; 0x3D65 and Koopman's 0xC86C (0x90D9) fall to HD 2
// beyond 18 bytes.) Among the 16, 0xC107 passes the fewest random byte corruptions (simulator
// model, 5 % of bytes XORed with random masks: 6.9e-6 of corrupted 31-byte frames, vs 1.6e-5 for
// 0x5935 and 2.2e-3 for the CRC-8 it replaces). Derivation and table: docs/protocol.md.
// One 256-entry table, computed at compile time and kept in flash on the AVR (512 bytes): ~18
// cycles per byte on the ATmega2560 (bench/bench_avr.py); docs/protocol.md has the figures.
#include <stddef.h>
#include <stdint.h>

namespace rover {
namespace util {

/// Initial register value (before the first byte).
constexpr uint16_t kCrc16Init = 0xFFFFu;
/// Value XORed into the register to give the CRC.
constexpr uint16_t kCrc16XorOut = 0x0000u;
/// Generator polynomial, normal (MSB-first) form without the x^16 term.
constexpr uint16_t kCrc16Poly = 0xC107u;
/// Longest codeword (data + 2 CRC bytes) [bytes] with Hamming distance 5: 257 bits -> 32 bytes.
/// Beyond it x^257 = 1 and two flipped bits 257 apart pass: frames must never be longer.
constexpr size_t kCrc16MaxCodewordHd5 = 32;

/// Feed one byte into a running register (start from kCrc16Init; finish with crc16_finish).
uint16_t crc16_update(uint16_t reg, uint8_t byte);
/// Final XOR of a running register.
constexpr uint16_t crc16_finish(uint16_t reg) { return static_cast<uint16_t>(reg ^ kCrc16XorOut); }
/// CRC-16 (parameters above) of len bytes at data (data may be null when len == 0).
uint16_t crc16(const uint8_t* data, size_t len);

}  // namespace util
}  // namespace rover
