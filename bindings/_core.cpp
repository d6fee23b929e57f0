// SPDX-License-Identifier: MIT
// megarover._core: one register_<name>(m) per bindings/register_<name>.cpp, listed by CMake in
// binding_list.inc. Nothing else belongs here.
#include <nanobind/nanobind.h>

#define MEGAROVER_BINDING(name) void register_##name(nanobind::module_& m);
#include "binding_list.inc"
#undef MEGAROVER_BINDING

NB_MODULE(_core, m) {
  m.doc() = "megarover native core: vehicle model (sim) and robot logic (firmware/core)";
#define MEGAROVER_BINDING(name) register_##name(m);
#include "binding_list.inc"
#undef MEGAROVER_BINDING
}
