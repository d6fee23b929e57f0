// SPDX-License-Identifier: MIT
#pragma once
// Constant tables in flash. On the AVR, a plain `const` table is copied into RAM at boot (the chip
// is Harvard: ordinary loads only reach RAM), and with 8 KB of RAM that matters: mark a table
// ROVER_PROGMEM and read its entries with rover_pgm_byte()/rover_pgm_word(). On the host both
// are plain reads, so portable code keeps compiling (and being tested) unchanged.
// hal_avr uses it for its own tables; firmware/core does not (yet): see the RAM notes in
// docs/wiring.md for the core tables that would gain most.
// The same goes for a large struct with default member initialisers: `T x;` is compiled as a copy
// of a constant image of T, and that image sits in RAM. For the core's BoardConfig and board
// Params, the HAL keeps the image in flash instead (`constexpr T kImage ROVER_PROGMEM{};`) and
// fills raw storage from it with rover_pgm_copy() (FlashDefault below).
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#if defined(__AVR__)
#include <avr/pgmspace.h>
#define ROVER_PROGMEM PROGMEM
#define rover_pgm_byte(p) pgm_read_byte(p)
#define rover_pgm_word(p) pgm_read_word(p)
#define rover_pgm_copy(dst, src, n) memcpy_P((dst), (src), (n))
#else
#define ROVER_PROGMEM
#define rover_pgm_byte(p) (*(p))
#define rover_pgm_word(p) (*(p))
#define rover_pgm_copy(dst, src, n) memcpy((dst), (src), (n))
#endif

namespace rover {
namespace hal {

/// A T whose bytes are copied from an image in flash, for trivially copyable structs only (the
/// core's Params and BoardConfig: numbers and enums). Never default-constructs T.
template <class T>
class FlashDefault {
 public:
  explicit FlashDefault(const T* image) { rover_pgm_copy(&_u.value, image, sizeof(T)); }
  T& get() { return _u.value; }

 private:
  union Storage {
    Storage() {}  // leaves value unconstructed: the copy from flash gives it its bytes
    T value;
  } _u;
};

}  // namespace hal
}  // namespace rover
