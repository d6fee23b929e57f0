cmake_minimum_required(VERSION 3.18)
project(megarover LANGUAGES C CXX)

# One build description serves three consumers: the host unit tests (ctest),
# the Python extension (scikit-build-core sets SKBUILD), and the fuzz targets.
option(MEGAROVER_TESTS "Build the host C++ unit tests" ON)
option(MEGAROVER_PYTHON "Build the nanobind extension megarover._core" OFF)
option(MEGAROVER_FUZZ "Build libFuzzer targets (needs clang)" OFF)
if(SKBUILD)
  set(MEGAROVER_PYTHON ON)
  set(MEGAROVER_TESTS OFF)
endif()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(cmake/warnings.cmake)

# The areas of firmware/core/src/rover/, in dependency order.
set(ROVER_CORE_AREAS util math sensing estimation control guidance link log app)
add_subdirectory(firmware/core)
add_subdirectory(sim)

if(MEGAROVER_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(firmware/tests)
  if(TARGET rover_sim)
    add_subdirectory(sim/tests)
  endif()
endif()

if(MEGAROVER_PYTHON)
  add_subdirectory(bindings)
endif()

if(MEGAROVER_FUZZ)
  add_subdirectory(firmware/fuzz)
endif()
