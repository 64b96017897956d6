# GoogleTest C-simulation testbenches. Each area keeps its tests in testbench/<area>/ and registers them
# with lmhls_add_test(<name> <sources...>); every test carries its area as a ctest label (ctest -L sba).
find_package(GTest REQUIRED)
include(GoogleTest)

add_library(lmhls_testbench_common STATIC common/alloc_counter.cpp common/condition_number.cpp)
target_include_directories(lmhls_testbench_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lmhls_testbench_common PUBLIC GTest::gtest Eigen3::Eigen)

# lmhls_tmpdir_fixture(<fixture> <tests or discovered test binaries...>): the tests run with a TMPDIR of
# their own, which a cleanup test requires to be empty when they are done (testbench/common/tmpdir_fixture.cmake).
function(lmhls_tmpdir_fixture fixture folder)
  add_test(NAME ${fixture}.setup COMMAND ${CMAKE_COMMAND} -DFOLDER=${folder} -DSTEP=setup
                                         -P ${PROJECT_SOURCE_DIR}/testbench/common/tmpdir_fixture.cmake)
  add_test(NAME ${fixture}.leaves_no_files COMMAND ${CMAKE_COMMAND} -DFOLDER=${folder} -DSTEP=check
                                                   -P ${PROJECT_SOURCE_DIR}/testbench/common/tmpdir_fixture.cmake)
  set_tests_properties(${fixture}.setup PROPERTIES FIXTURES_SETUP ${fixture} LABELS ${fixture})
  set_tests_properties(${fixture}.leaves_no_files PROPERTIES FIXTURES_CLEANUP ${fixture} LABELS ${fixture})
endfunction()

# Every testbench parses GoogleTest and Eigen, most nlohmann_json: once, into a precompiled header that the
# test binaries reuse (compiled as they are: position-independent executables, the same definitions). No
# test configures these headers by macros, so including them first changes nothing.
set(lmhls_testbench_definitions LMHLS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" LMHLS_BINARY_DIR="${PROJECT_BINARY_DIR}")
add_library(lmhls_testbench_pch OBJECT common/testbench_pch.cpp)
set_target_properties(lmhls_testbench_pch PROPERTIES POSITION_INDEPENDENT_CODE OFF)
target_compile_options(lmhls_testbench_pch PRIVATE -fPIE)
target_compile_definitions(lmhls_testbench_pch PRIVATE ${lmhls_testbench_definitions})
target_link_libraries(lmhls_testbench_pch PRIVATE lmhls_host GTest::gtest_main)
target_precompile_headers(lmhls_testbench_pch PRIVATE <gtest/gtest.h> <Eigen/Dense> <nlohmann/json.hpp>)

# lmhls_add_test(<name> <sources...> [NO_PCH] [LABELS <more labels...>] [PROPERTIES <ctest properties...>]):
# a GoogleTest binary whose cases are registered one by one, labelled with the folder's area. NO_PCH for a
# binary with definitions of its own (a precompiled header must see the same ones).
function(lmhls_add_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "NO_PCH" "" "LABELS;PROPERTIES")
  add_executable(${name} ${arg_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE lmhls_host lmhls_testbench_common GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE ${lmhls_testbench_definitions})
  if(NOT arg_NO_PCH)
    target_precompile_headers(${name} REUSE_FROM lmhls_testbench_pch)
  endif()
  get_filename_component(area ${CMAKE_CURRENT_SOURCE_DIR} NAME)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 600 ${arg_PROPERTIES})
  # gtest_discover_tests splits a list-valued property into separate arguments, so a second label would
  # become a property name. The labels are set by an include file that ctest reads after the discovered
  # tests (and their list, <name>_TESTS) are defined.
  set(labels ${area} ${arg_LABELS})
  set(label_file ${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake)
  file(WRITE ${label_file} "if(${name}_TESTS)\n  set_tests_properties(\${${name}_TESTS} PROPERTIES LABELS \"${labels}\")\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${label_file})
endfunction()

# The hand-off checks are strict compiles with gcc's flags and testbenches that build their own sanitized
# twins; a sanitizer build (cmake/lmhls_reliability.cmake) leaves them to the normal build.
file(GLOB lmhls_test_areas LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${lmhls_test_areas})
  get_filename_component(area ${dir} NAME)
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt AND NOT (LMHLS_SANITIZE AND area STREQUAL "handoff"))
    add_subdirectory(${dir})
  endif()
endforeach()
