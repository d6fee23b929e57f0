// SPDX-License-Identifier: MIT
#pragma once
// What the binding files share besides Repr (repr.h): the plain-struct binding macros, bytes <->
// pointer, and numpy arrays that own their data.
//
// A plain struct's fields are listed once per struct, as an X-macro LIST(X, T) that expands
// X(T, field) for each field, e.g. `#define ROVER_POSE(X, T) X(T, x_m) X(T, y_m) X(T, yaw_rad)`.
// That one list drives the attributes, the __repr__ ("Pose(x_m=0, y_m=0, yaw_rad=0)") and, for
// small value structs, the keyword constructor, so they cannot drift apart. The field expanders
// below yield call-chain (or argument-list) fragments: FIELDS(ROVER_DEF_RW, Pose) is
// `.def_rw("x_m", &Pose::x_m) .def_rw("y_m", &Pose::y_m) ...`, appended to an nb::class_.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

#include <cstddef>
#include <cstdint>
#include <new>
#include <utility>
#include <vector>

#include "repr.h"

/// Read-write / read-only attribute of one field.
#define ROVER_DEF_RW(T, f) .def_rw(#f, &T::f)
#define ROVER_DEF_RO(T, f) .def_ro(#f, &T::f)
/// One field of the __repr__.
#define ROVER_REPR_FIELD(T, f) .field(#f, v.f)
/// One field of the keyword constructor: parameter, assignment, keyword with the C++ default.
#define ROVER_KW_PARAM(T, f) , decltype(T::f) f
#define ROVER_KW_SET(T, f) self->f = f;
#define ROVER_KW_ARG(T, f) , ::nanobind::arg(#f) = T{}.f

/// Adds __repr__ "Type(a=..., b=...)" over the listed fields to the nb::class_ expression cls;
/// yields it.
#define ROVER_DEF_REPR(cls, Type, FIELDS)                                         \
  (cls).def("__repr__", [](const Type& v) {                                       \
    return ::megarover_bindings::Repr(#Type) FIELDS(ROVER_REPR_FIELD, Type).str(); \
  })

/// Adds the fields (DEF: ROVER_DEF_RW or ROVER_DEF_RO), then __repr__, to the nb::class_
/// expression cls; yields it.
#define ROVER_DEF_FIELDS(cls, Type, FIELDS, DEF) ROVER_DEF_REPR((cls) FIELDS(DEF, Type), Type, FIELDS)

/// Adds to the nb::class_ expression cls a keyword constructor Type(a=..., b=...) whose defaults are
/// the C++ member defaults; yields it.
#define ROVER_DEF_KW_INIT(cls, Type, FIELDS)         \
  (cls).def(                                         \
      "__init__",                                    \
      [](Type* self FIELDS(ROVER_KW_PARAM, Type)) {  \
        new (self) Type();                           \
        FIELDS(ROVER_KW_SET, Type)                   \
      } FIELDS(ROVER_KW_ARG, Type))

/// Binds a plain struct as module.Type: default constructor, read-write fields, __repr__; yields
/// the nb::class_ (a reference to a temporary: chain more .def calls on it in the same statement,
/// or copy it, `auto cls = ROVER_BIND_STRUCT(...);`). _DOC also gives the class a docstring; _RO makes
/// the fields read-only (counters the C++ side fills); VALUE also gives it the keyword constructor
/// (small value structs).
#define ROVER_BIND_STRUCT(module, Type, FIELDS) \
  ROVER_DEF_FIELDS(::nanobind::class_<Type>(module, #Type).def(::nanobind::init<>()), Type, FIELDS, ROVER_DEF_RW)
#define ROVER_BIND_STRUCT_DOC(module, Type, FIELDS, DOC) \
  ROVER_DEF_FIELDS(::nanobind::class_<Type>(module, #Type, DOC).def(::nanobind::init<>()), Type, FIELDS, ROVER_DEF_RW)
#define ROVER_BIND_STRUCT_RO(module, Type, FIELDS) \
  ROVER_DEF_FIELDS(::nanobind::class_<Type>(module, #Type).def(::nanobind::init<>()), Type, FIELDS, ROVER_DEF_RO)
#define ROVER_BIND_VALUE_STRUCT(module, Type, FIELDS) \
  ROVER_DEF_KW_INIT(ROVER_BIND_STRUCT(module, Type, FIELDS), Type, FIELDS)

namespace megarover_bindings {

/// The bytes of a Python `bytes` object, for the C++ pointer + length inputs.
inline const uint8_t* bytes_ptr(const nanobind::bytes& b) { return reinterpret_cast<const uint8_t*>(b.c_str()); }

/// A 1-D numpy array that takes over the vector (freed with the array).
template <typename T>
nanobind::ndarray<nanobind::numpy, T, nanobind::ndim<1>> to_numpy(std::vector<T>&& values) {
  namespace nb = nanobind;
  auto* owned = new std::vector<T>(std::move(values));
  nb::capsule owner(owned, [](void* p) noexcept { delete static_cast<std::vector<T>*>(p); });
  return nb::ndarray<nb::numpy, T, nb::ndim<1>>(owned->data(), {owned->size()}, owner);
}

}  // namespace megarover_bindings
