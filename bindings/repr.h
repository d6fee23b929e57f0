// SPDX-License-Identifier: MIT
#pragma once
// One __repr__ builder for every binding file: "Name(a=1, b=0.5, c=Enum.x, d=Other(...))".
#include <nanobind/nanobind.h>

#include <sstream>
#include <string>
#include <type_traits>

#include "rover/math/vec2.h"

namespace megarover_bindings {

class Repr {
 public:
  explicit Repr(const char* name) { _os << name << "("; }

  template <typename T>
  Repr& field(const char* name, const T& value) {
    namespace nb = nanobind;
    _os << (_first ? "" : ", ") << name << "=";
    _first = false;
    if constexpr (std::is_enum_v<T>) {
      _os << nb::str(nb::cast(value)).c_str();
    } else if constexpr (std::is_same_v<T, bool>) {
      _os << (value ? "True" : "False");
    } else if constexpr (std::is_same_v<T, char>) {
      _os << nb::repr(nb::cast(value)).c_str();
    } else if constexpr (std::is_integral_v<T>) {
      _os << static_cast<long long>(value);
    } else if constexpr (std::is_floating_point_v<T>) {
      _os << value;
    } else if constexpr (std::is_same_v<T, const char*> || std::is_same_v<T, char*>) {
      _os << "'" << value << "'";
    } else if constexpr (std::is_same_v<T, rover::math::Vec2>) {
      _os << "(" << value.x << ", " << value.y << ")";
    } else {
      _os << nb::repr(nb::cast(value, nb::rv_policy::copy)).c_str();
    }
    return *this;
  }

  std::string str() { return _os.str() + ")"; }

 private:
  std::ostringstream _os;
  bool _first{true};
};

}  // namespace megarover_bindings
