# GoogleTest C-simulation testbenches. Each area keeps its tests in testbench/<area>/ and registers them
# with lmhls_add_test(<name> <sources...>).
include(GoogleTest)

add_library(lmhls_testbench_common STATIC common/alloc_counter.cpp)
target_include_directories(lmhls_testbench_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lmhls_testbench_common PUBLIC GTest::gtest)

function(lmhls_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE lmhls_host lmhls_testbench_common GTest::gtest_main)
  target_compile_options(${name} PRIVATE -Wall -Wextra -Wno-unknown-pragmas -Wno-unused-label)
  target_compile_definitions(${name} PRIVATE LMHLS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             LMHLS_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 600)
endfunction()

file(GLOB lmhls_test_areas LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${lmhls_test_areas})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
