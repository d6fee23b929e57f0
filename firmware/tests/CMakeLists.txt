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
