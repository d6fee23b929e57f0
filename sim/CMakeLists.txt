# sim/: host-only C++17 (plant, world, sensor synthesis, stepper). Uses the core.
# Every .cpp under sim/ except the tests: plant, world, sensors, util, link, sitl.
file(GLOB_RECURSE ROVER_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER ROVER_SIM_SOURCES EXCLUDE REGEX "/sim/tests/")
if(NOT ROVER_SIM_SOURCES)
  return()
endif()
add_library(rover_sim STATIC ${ROVER_SIM_SOURCES})
target_include_directories(rover_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
# The stepper runs the real boards (rover::app), so the whole core is linked.
target_link_libraries(rover_sim PUBLIC rover_core)
set_target_properties(rover_sim PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
# The plant's inner loop is the hot path of every simulation.
target_compile_options(rover_sim PRIVATE -O3)
megarover_strict_warnings(rover_sim)
# The shear-stress quadrature vectorises only without errno from sqrt; no FMA contraction keeps
# its CPU-specific clones (shear_friction.cpp) bit-identical to each other.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/plant/shear_friction.cpp PROPERTIES
  COMPILE_OPTIONS "-fno-math-errno;-ffp-contract=off")
