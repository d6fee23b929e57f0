# sim/: host-only C++17 (plant, world, sensor synthesis, stepper). Uses the core.
file(GLOB_RECURSE ROVER_SIM_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/plant/*.cpp)
if(NOT ROVER_SIM_SOURCES)
  return()
endif()
add_library(rover_sim STATIC ${ROVER_SIM_SOURCES})
target_include_directories(rover_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
# The plant needs only the shared PWM map; the stepper (later) will need the boards.
target_link_libraries(rover_sim PUBLIC rover_control)
set_target_properties(rover_sim PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
# The plant's inner loop is the hot path of every simulation.
target_compile_options(rover_sim PRIVATE -O3)
megarover_strict_warnings(rover_sim)
