# libFuzzer targets (clang only): every fuzz_<name>.cpp here becomes its own executable
# fuzz_<name>, linked with rover_core. The core libraries are instrumented too (coverage and
# sanitizers), otherwise libFuzzer would see no coverage inside the code under test.
#   cmake -S . -B build/fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang \
#         -DMEGAROVER_FUZZ=ON -DMEGAROVER_TESTS=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo
#   cmake --build build/fuzz --target run_fuzz      # each target for MEGAROVER_FUZZ_SECONDS
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "MEGAROVER_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()

set(MEGAROVER_FUZZ_SECONDS 60 CACHE STRING "Run time of each fuzz target in run_fuzz [s]")
set(MEGAROVER_FUZZ_CORPUS_DIR "${PROJECT_SOURCE_DIR}/fuzz-corpus" CACHE PATH
    "Writable corpus folder; each target uses its own sub-folder")

set(_sanitize -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)

# clang's -Wconversion also implies -Wsign-conversion, which gcc's (the host policy) does not:
# switch it off here so a clang-only warning in any area cannot stop the fuzz build.
foreach(area IN LISTS ROVER_CORE_AREAS)
  get_target_property(_type rover_${area} TYPE)
  if(_type STREQUAL "STATIC_LIBRARY")
    target_compile_options(rover_${area} PRIVATE -fsanitize=fuzzer-no-link ${_sanitize} -Wno-sign-conversion)
  endif()
endforeach()

# Seeds that live outside this folder, per target (read only; libFuzzer writes to the corpus).
set(_seeds_fuzz_nmea_parser "${PROJECT_SOURCE_DIR}/../shared/data/nmea")

file(GLOB _fuzz_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
set(_run_commands "")
set(_fuzz_targets "")
foreach(src IN LISTS _fuzz_sources)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE rover_core)
  set_target_properties(${name} PROPERTIES CXX_STANDARD 17)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer ${_sanitize})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer ${_sanitize})
  megarover_strict_warnings(${name})
  target_compile_options(${name} PRIVATE -Wno-sign-conversion)
  list(APPEND _fuzz_targets ${name})

  set(_args -max_total_time=${MEGAROVER_FUZZ_SECONDS} -max_len=4096 -print_final_stats=1)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.dict)
    list(APPEND _args -dict=${CMAKE_CURRENT_SOURCE_DIR}/${name}.dict)
  endif()
  set(_dirs ${MEGAROVER_FUZZ_CORPUS_DIR}/${name})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/seeds/${name})
    list(APPEND _dirs ${CMAKE_CURRENT_SOURCE_DIR}/seeds/${name})
  endif()
  if(DEFINED _seeds_${name} AND EXISTS ${_seeds_${name}})
    list(APPEND _dirs ${_seeds_${name}})
  endif()
  list(APPEND _run_commands
    COMMAND ${CMAKE_COMMAND} -E make_directory ${MEGAROVER_FUZZ_CORPUS_DIR}/${name}
    COMMAND $<TARGET_FILE:${name}> ${_args} ${_dirs})
endforeach()

if(_fuzz_targets)
  # Bounded run of every target in turn; fails on the first crash or sanitizer report.
  add_custom_target(run_fuzz ${_run_commands} DEPENDS ${_fuzz_targets} USES_TERMINAL
    COMMENT "Fuzzing each target for ${MEGAROVER_FUZZ_SECONDS} s")
endif()
