# A user's project built against an installed lmhls (testbench/install/run_consumer_test.cmake).
cmake_minimum_required(VERSION 3.20)
project(lmhls_consumer LANGUAGES CXX)

find_package(lmhls ${LMHLS_EXPECTED_VERSION} EXACT REQUIRED)

# The installed CLI reports the same version as the package.
execute_process(COMMAND ${LMHLS_EXECUTABLE} --version OUTPUT_VARIABLE cli_version OUTPUT_STRIP_TRAILING_WHITESPACE
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR NOT cli_version STREQUAL "lmhls ${lmhls_VERSION}")
  message(FATAL_ERROR "installed CLI ${LMHLS_EXECUTABLE} says '${cli_version}', package is ${lmhls_VERSION}")
endif()

# Kernels only, as an HLS engineer's testbench would use them: C++14, no other dependency.
add_executable(kernel_consumer kernel_consumer.cpp)
target_link_libraries(kernel_consumer PRIVATE lmhls::kernels)
set_target_properties(kernel_consumer PROPERTIES CXX_STANDARD 14 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)

# The host library: the same refinement the CLI runs.
add_executable(host_consumer host_consumer.cpp)
target_link_libraries(host_consumer PRIVATE lmhls::host)
