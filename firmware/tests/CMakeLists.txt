# Host unit tests of firmware/core: one test executable per area (test_<area>),
# built from firmware/tests/<area>/test_*.cpp, each file testing one module.
include(GoogleTest)
foreach(area IN LISTS ROVER_CORE_AREAS)
  file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/test_*.cpp)
  if(_tests)
    add_executable(test_${area} ${_tests})
    target_link_libraries(test_${area} PRIVATE rover_${area} GTest::gtest_main)
    target_include_directories(test_${area} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    set_target_properties(test_${area} PROPERTIES CXX_STANDARD 17)
    target_compile_definitions(test_${area} PRIVATE
      MEGAROVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    megarover_strict_warnings(test_${area})
    add_test(NAME core_${area} COMMAND test_${area})
  endif()
endforeach()

# SD card + FAT logger (firmware/hal_avr/sd: every .cpp there except *_avr.cpp is portable), tested
# against mkfs.vfat images read back with mtools and checked with fsck.vfat (skipped if missing).
file(GLOB _sdfat_src CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/firmware/hal_avr/sd/*.cpp)
list(FILTER _sdfat_src EXCLUDE REGEX "_avr\\.cpp$")
add_library(sdfat_portable STATIC ${_sdfat_src})
target_include_directories(sdfat_portable PUBLIC ${PROJECT_SOURCE_DIR}/firmware/hal_avr/sd)
target_link_libraries(sdfat_portable PUBLIC rover_log)
target_compile_options(sdfat_portable PRIVATE -fno-exceptions -fno-rtti)
set_target_properties(sdfat_portable PROPERTIES CXX_STANDARD 14 CXX_EXTENSIONS ON)
megarover_strict_warnings(sdfat_portable)
file(GLOB _sdfat_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sdfat/test_*.cpp)
add_executable(test_sdfat ${_sdfat_tests})
target_link_libraries(test_sdfat PRIVATE sdfat_portable GTest::gtest_main)
set_target_properties(test_sdfat PROPERTIES CXX_STANDARD 17)
megarover_strict_warnings(test_sdfat)
add_test(NAME sdfat COMMAND test_sdfat)
