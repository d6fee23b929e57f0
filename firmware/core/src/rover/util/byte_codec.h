// SPDX-License-Identifier: MIT
#pragma once
// Explicit little-endian put/get of fixed-width values into byte arrays, for wire formats shared by
// the AVR and the host. Never memcpy a struct onto the wire: padding and int size differ (AVR int is
// 16-bit). Floats travel as their IEEE-754 binary32 bit pattern (AVR float is binary32 too).
#include <stddef.h>
#include <stdint.h>
#include <string.h>

namespace rover {
namespace util {

static_assert(sizeof(float) == 4, "wire floats are IEEE-754 binary32");

inline void put_u8(uint8_t* p, uint8_t v) { p[0] = v; }
inline void put_u16(uint8_t* p, uint16_t v) {
  p[0] = static_cast<uint8_t>(v & 0xFFu);
  p[1] = static_cast<uint8_t>(v >> 8);
}
inline void put_u32(uint8_t* p, uint32_t v) {
  p[0] = static_cast<uint8_t>(v & 0xFFu);
  p[1] = static_cast<uint8_t>((v >> 8) & 0xFFu);
  p[2] = static_cast<uint8_t>((v >> 16) & 0xFFu);
  p[3] = static_cast<uint8_t>(v >> 24);
}
// Signed values go through their unsigned two's-complement pattern (conversion to unsigned is
// defined modulo 2^n; the reverse below is implementation-defined but two's complement on gcc/avr-gcc).
inline void put_i16(uint8_t* p, int16_t v) { put_u16(p, static_cast<uint16_t>(v)); }
inline void put_i32(uint8_t* p, int32_t v) { put_u32(p, static_cast<uint32_t>(v)); }
inline void put_f32(uint8_t* p, float v) {
  uint32_t bits;
  memcpy(&bits, &v, sizeof bits);  // the one sanctioned type pun: a scalar, not a struct
  put_u32(p, bits);
}

inline uint8_t get_u8(const uint8_t* p) { return p[0]; }
inline uint16_t get_u16(const uint8_t* p) {
  // Widen before shifting: p[1] << 8 on a promoted 16-bit AVR int would overflow.
  return static_cast<uint16_t>(p[0] | (static_cast<uint16_t>(p[1]) << 8));
}
inline uint32_t get_u32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | (static_cast<uint32_t>(p[1]) << 8) |
         (static_cast<uint32_t>(p[2]) << 16) | (static_cast<uint32_t>(p[3]) << 24);
}
inline int16_t get_i16(const uint8_t* p) { return static_cast<int16_t>(get_u16(p)); }
inline int32_t get_i32(const uint8_t* p) { return static_cast<int32_t>(get_u32(p)); }
inline float get_f32(const uint8_t* p) {
  const uint32_t bits = get_u32(p);
  float v;
  memcpy(&v, &bits, sizeof v);
  return v;
}

/// Sequential little-endian writer over a caller buffer; never writes past capacity. Once a put
/// does not fit, ok() stays false and later puts write nothing.
class ByteWriter {
 public:
  /// buf may be null only when capacity == 0.
  ByteWriter(uint8_t* buf, size_t capacity) : _buf(buf), _cap(capacity) {}

  void u8(uint8_t v) { if (reserve(1)) put_u8(_buf + _pos - 1, v); }
  void u16(uint16_t v) { if (reserve(2)) put_u16(_buf + _pos - 2, v); }
  void u32(uint32_t v) { if (reserve(4)) put_u32(_buf + _pos - 4, v); }
  void i16(int16_t v) { if (reserve(2)) put_i16(_buf + _pos - 2, v); }
  void i32(int32_t v) { if (reserve(4)) put_i32(_buf + _pos - 4, v); }
  void f32(float v) { if (reserve(4)) put_f32(_buf + _pos - 4, v); }

  /// Bytes written so far.
  size_t size() const { return _pos; }
  /// False once any put did not fit.
  bool ok() const { return _ok; }

 private:
  bool reserve(size_t n) {
    if (!_ok || _cap - _pos < n) {
      _ok = false;
      return false;
    }
    _pos += n;
    return true;
  }

  uint8_t* _buf;
  size_t _cap;
  size_t _pos{0};
  bool _ok{true};
};

/// Sequential little-endian reader; reads past the end return 0 and clear ok().
class ByteReader {
 public:
  /// buf may be null only when size == 0.
  ByteReader(const uint8_t* buf, size_t size) : _buf(buf), _size(size) {}

  uint8_t u8() { return take(1) ? get_u8(_buf + _pos - 1) : 0u; }
  uint16_t u16() { return take(2) ? get_u16(_buf + _pos - 2) : 0u; }
  uint32_t u32() { return take(4) ? get_u32(_buf + _pos - 4) : 0u; }
  int16_t i16() { return take(2) ? get_i16(_buf + _pos - 2) : static_cast<int16_t>(0); }
  int32_t i32() { return take(4) ? get_i32(_buf + _pos - 4) : 0; }
  float f32() { return take(4) ? get_f32(_buf + _pos - 4) : 0.0f; }

  /// Bytes consumed so far.
  size_t position() const { return _pos; }
  /// Bytes left to read.
  size_t remaining() const { return _size - _pos; }
  /// False once any read ran past the end.
  bool ok() const { return _ok; }

 private:
  bool take(size_t n) {
    if (!_ok || _size - _pos < n) {
      _ok = false;
      return false;
    }
    _pos += n;
    return true;
  }

  const uint8_t* _buf;
  size_t _size;
  size_t _pos{0};
  bool _ok{true};
};

}  // namespace util
}  // namespace rover
