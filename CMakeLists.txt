cmake_minimum_required(VERSION 3.20)
project(lmhls VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs features2d flann calib3d)
find_package(GTest REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(benchmark QUIET)
include(cmake/lmhls_reliability.cmake)  # LMHLS_SANITIZE, LMHLS_FUZZ (issue 15)

# hls/: header-only synthesizable kernels. Included as "hls/<area>/<file>.hpp" from the repository root.
add_library(lmhls_hls INTERFACE)
target_include_directories(lmhls_hls INTERFACE ${PROJECT_SOURCE_DIR})
# Vendor pragmas are meaningless to g++; everything else stays a warning.
target_compile_options(lmhls_hls INTERFACE -Wall -Wextra -Wno-unknown-pragmas -Wno-unused-label)
# C-simulation speed (issue 12, docs/rfm.md): the kernels never read errno nor enable floating-point
# traps, so sqrt inlines and the branch-free fused pass vectorises; results are unchanged (not -ffast-math).
target_compile_options(lmhls_hls INTERFACE -fno-math-errno -fno-trapping-math)
option(LMHLS_NATIVE "C-simulation for this machine's instruction set (-march=native); OFF = portable" OFF)
if(LMHLS_NATIVE)
  target_compile_options(lmhls_hls INTERFACE -march=native)
endif()

enable_testing()
add_subdirectory(host)
# Version header, install rules, CMake package and the Python module (issue 13).
include(cmake/lmhls_install.cmake)
add_subdirectory(testbench)
add_subdirectory(fuzz)
if(benchmark_FOUND)
  add_subdirectory(benchmarks)
else()
  message(STATUS "Google Benchmark not found: benchmarks are not built")
endif()
