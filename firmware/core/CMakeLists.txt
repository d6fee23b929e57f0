# firmware/core: the robot logic, one static library per area so that a broken
# area cannot stop the others' tests from building. The source list IS the
# directory: every .cpp under src/rover/<area>/ belongs to rover_<area>; the AVR
# build (firmware/avr) globs the same folders, so there is no second list.
# ROVER_CORE_AREAS is set by the top-level CMakeLists.txt (the tests use it too).

# Which areas each area may use (keep acyclic; util and math are the base).
set(ROVER_DEPS_util "")
set(ROVER_DEPS_math util)
set(ROVER_DEPS_sensing util math)
set(ROVER_DEPS_estimation util math)
set(ROVER_DEPS_control util math)
set(ROVER_DEPS_guidance util math sensing control)
set(ROVER_DEPS_link util)
set(ROVER_DEPS_log util)
set(ROVER_DEPS_app util math sensing estimation control guidance link log)

foreach(area IN LISTS ROVER_CORE_AREAS)
  file(GLOB_RECURSE _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/rover/${area}/*.cpp)
  if(_srcs)
    add_library(rover_${area} STATIC ${_srcs})
    target_include_directories(rover_${area} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
    set_target_properties(rover_${area} PROPERTIES CXX_STANDARD 14 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS ON)
    target_compile_options(rover_${area} PRIVATE -fno-exceptions -fno-rtti)
    megarover_strict_warnings(rover_${area})
    foreach(dep IN LISTS ROVER_DEPS_${area})
      target_link_libraries(rover_${area} PUBLIC rover_${dep})
    endforeach()
  else()
    add_library(rover_${area} INTERFACE)
    target_include_directories(rover_${area} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
    foreach(dep IN LISTS ROVER_DEPS_${area})
      target_link_libraries(rover_${area} INTERFACE rover_${dep})
    endforeach()
  endif()
endforeach()

# Everything the boards run, for the simulator and the bindings.
add_library(rover_core INTERFACE)
foreach(area IN LISTS ROVER_CORE_AREAS)
  target_link_libraries(rover_core INTERFACE rover_${area})
endforeach()
