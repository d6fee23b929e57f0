// SPDX-License-Identifier: MIT
#pragma once
// Each bindings/register_<name>.cpp defines `void register_<name>(nanobind::module_& m)`; CMake
// lists them for _core.cpp (no manual registration needed). Bindings only translate (no logic).
#include <nanobind/nanobind.h>
