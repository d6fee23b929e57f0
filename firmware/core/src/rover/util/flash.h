// SPDX-License-Identifier: MIT
#pragma once
// Constant tables and strings in flash on the AVR. The ATmega2560 is a Harvard machine: ordinary
// loads only reach RAM, so avr-gcc copies every `const` table, string literal and default-struct
// image into RAM at boot (8 KB in all). A table marked ROVER_PROGMEM stays in flash instead, and
// is read ONLY through the helpers below (a plain dereference of a flash address reads RAM on the
// AVR: wrong data, no warning). On the host ROVER_PROGMEM is empty and the helpers are plain
// memory reads, so the same code is compiled and tested there unchanged.
// The AVR side calls avr-libc's memcpy_P, declared here rather than through <avr/pgmspace.h> (the
// core includes no avr/* header) with avr-libc's exact signature, so a HAL file may include both.
// This is the flash API of the HAL too (hal_avr/progmem.h builds on it). ROVER_PROGMEM data must
// sit in the low 64 KB of flash, where avr-libc's linker script puts every .progmem section
// (before the code).
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#if defined(__AVR__)
/// Places a namespace-scope or static constant in flash (an address usable only by the helpers).
#define ROVER_PROGMEM __attribute__((__progmem__))
/// A string literal in flash; the expression is its flash address (avr-libc's PSTR).
#define ROVER_PSTR(s)                                    \
  (__extension__({                                       \
    static const char rover_pstr_[] ROVER_PROGMEM = (s); \
    &rover_pstr_[0];                                     \
  }))
extern "C" {
void* memcpy_P(void* dest, const void* src, size_t n);
}
#else
#define ROVER_PROGMEM
#define ROVER_PSTR(s) (s)
#endif

/// Defines `const char* name(Type v)` (RAM strings, as host tools, tests and bindings use them)
/// and its flash twin `const char* name_flash(Type v)` (ROVER_PSTR: a flash address on the AVR,
/// for AVR code that prints names without spending RAM; the same strings on the host) from one
/// X-macro LIST of (enumerator, "text"); `fallback` names a value outside the enum.
#define ROVER_NAME_FUNCTIONS(name, Type, LIST, fallback) \
  const char* name(Type v) {                             \
    switch (v) { LIST(ROVER_NAME_CASE) }                 \
    return fallback;                                     \
  }                                                      \
  const char* name##_flash(Type v) {                     \
    switch (v) { LIST(ROVER_PSTR_NAME_CASE) }            \
    return ROVER_PSTR(fallback);                         \
  }
#define ROVER_NAME_CASE(value, text) \
  case value:                        \
    return text;
#define ROVER_PSTR_NAME_CASE(value, text) \
  case value:                             \
    return ROVER_PSTR(text);

namespace rover {
namespace util {

/// The byte at a flash address.
inline uint8_t flash_byte(const void* p) {
#if defined(__AVR__)
  uint8_t b;
  // Flash never changes while running, so the load need not be volatile (lets it be merged).
  __asm__("lpm %0, Z" : "=r"(b) : "z"(p));
  return b;
#else
  return *static_cast<const uint8_t*>(p);
#endif
}

/// The 16-bit word at a flash address, with no call (two LPM): for lookup tables in hot loops.
inline uint16_t flash_u16(const void* p) {
#if defined(__AVR__)
  uint16_t w;
  __asm__("lpm %A0, Z+\n\tlpm %B0, Z" : "=r"(w), "+z"(p));
  return w;
#else
  uint16_t w;
  memcpy(&w, p, sizeof w);
  return w;
#endif
}

/// The 32-bit word at a flash address, with no call (four LPM).
inline uint32_t flash_u32(const void* p) {
#if defined(__AVR__)
  uint32_t w;
  __asm__("lpm %A0, Z+\n\tlpm %B0, Z+\n\tlpm %C0, Z+\n\tlpm %D0, Z" : "=r"(w), "+z"(p));
  return w;
#else
  uint32_t w;
  memcpy(&w, p, sizeof w);
  return w;
#endif
}

/// The character at a flash address.
inline char flash_char(const char* p) { return static_cast<char>(flash_byte(p)); }

/// Copy n bytes from flash to RAM.
inline void flash_copy(void* dst, const void* src, size_t n) {
#if defined(__AVR__)
  memcpy_P(dst, src, n);
#else
  memcpy(dst, src, n);
#endif
}

/// A RAM copy of a trivially copyable object in flash (a table row, a default image). The copy
/// is never default-constructed first: that would bring back the RAM image this avoids.
template <class T>
T flash_read(const T* src) {
  static_assert(__is_trivially_copyable(T), "flash_read copies bytes: T must be trivially copyable");
  union Raw {
    Raw() {}  // leaves value unconstructed: its bytes come from flash
    T value;
  } raw;
  void* const dst = &raw.value;
  // Words inline (a memcpy_P call costs ~40 cycles: too much per digit or per table lookup).
  if (sizeof(T) == 4) {
    const uint32_t w = flash_u32(src);
    memcpy(dst, &w, sizeof w);
  } else if (sizeof(T) == 2) {
    const uint16_t w = flash_u16(src);
    memcpy(dst, &w, sizeof w);
  } else if (sizeof(T) == 1) {
    const uint8_t b = flash_byte(src);
    memcpy(dst, &b, sizeof b);
  } else {
    flash_copy(dst, src, sizeof(T));
  }
  return raw.value;
}

/// A value-initialised T (its member defaults) kept in flash, one per type used; read it with
/// flash_default<T>().
template <class T>
constexpr T kFlashDefault ROVER_PROGMEM{};

/// T with its default member values, copied from flash: `x = util::flash_default<T>();` instead
/// of `x = T();`, which avr-gcc compiles as a copy of a RAM image for structs of many non-zero
/// defaults (NaN, gains).
template <class T>
T flash_default() {
  return flash_read(&kFlashDefault<T>);
}

/// Length of a NUL-terminated string in flash.
inline size_t flash_strlen(const char* s) {
  size_t n = 0;
  while (flash_char(s + n) != '\0') ++n;
  return n;
}

/// True if the n RAM characters at text (not NUL-terminated) equal the whole flash string.
inline bool flash_equals(const char* text, size_t n, const char* flash_str) {
  for (size_t i = 0; i < n; ++i) {
    const char c = flash_char(flash_str + i);
    if (c == '\0' || c != text[i]) return false;
  }
  return flash_char(flash_str + n) == '\0';
}

}  // namespace util
}  // namespace rover
