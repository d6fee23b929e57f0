// SPDX-License-Identifier: MIT
#pragma once
// Flash for the HAL: the core's rover/util/flash.h (ROVER_PROGMEM, ROVER_PSTR, flash_byte()...,
// the `*_name_flash()` name functions) is the one flash API of both layers; this header only adds
// what the HAL needs on top of it. A large struct with default member initialisers is compiled,
// for `T x;`, as a copy of a constant image of T that sits in RAM; for the core's BoardConfig and
// board Params the HAL fills raw storage from the core's flash image of T instead (FlashDefault).
// Print takes flash strings as __FlashStringHelper (F()); flash_text() makes one of a core flash
// string.
#include "rover/util/flash.h"

class __FlashStringHelper;

namespace rover {
namespace hal {

/// A T with its default member values, copied from the flash image util::kFlashDefault<T>, for
/// trivially copyable structs only (the core's Params and BoardConfig: numbers and enums). Unlike
/// util::flash_default<T>(), never a T on the stack besides this one (a board's Params is large).
template <class T>
class FlashDefault {
 public:
  FlashDefault() { util::flash_copy(&_u.value, &util::kFlashDefault<T>, sizeof(T)); }
  T& get() { return _u.value; }

 private:
  union Storage {
    Storage() {}  // leaves value unconstructed: the copy from flash gives it its bytes
    T value;
  } _u;
};

/// A flash string of the core (ROVER_PSTR, a `*_name_flash()` result) as Print prints it.
inline const __FlashStringHelper* flash_text(const char* flash_str) {
  return reinterpret_cast<const __FlashStringHelper*>(flash_str);
}

}  // namespace hal
}  // namespace rover
