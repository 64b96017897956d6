# A user's project built against an installed lmhls (testbench/install/run_consumer_test.cmake).
cmake_minimum_required(VERSION 3.20)
project(lmhls_consumer LANGUAGES CXX)

# The components a kernel testbench and a refinement tool need: only their own dependencies are looked up
# (Eigen3 and nlohmann_json, not OpenCV, CHOLMOD, SQLite or CLI11).
find_package(lmhls ${LMHLS_EXPECTED_VERSION} EXACT REQUIRED COMPONENTS kernels rfm)
foreach(absent lmhls::image lmhls::ba lmhls::colmap lmhls::host opencv_core CHOLMOD::CHOLMOD SQLite::SQLite3 CLI11::CLI11)
  if(TARGET ${absent})
    message(FATAL_ERROR "find_package(lmhls COMPONENTS kernels rfm) defined ${absent}")
  endif()
endforeach()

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

# The RFM component alone: the same refinement the CLI runs.
add_executable(host_consumer host_consumer.cpp)
target_link_libraries(host_consumer PRIVATE lmhls::rfm)

# Every component, as a user of the whole host library asks for it.
find_package(lmhls ${LMHLS_EXPECTED_VERSION} EXACT REQUIRED COMPONENTS host)
add_executable(all_consumer host_consumer.cpp)
target_link_libraries(all_consumer PRIVATE lmhls::host)
