cmake_minimum_required(VERSION 3.20)
project(lmhls VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)

option(BUILD_TESTING "Build the testbenches, the fuzz replays and the hand-off checks (ctest)" ON)
option(LMHLS_BUILD_BENCHMARKS "Build the benchmarks (needs Google Benchmark)" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
include(lmhls_build_flags)   # warnings and C-simulation flags of this build (not exported)
include(lmhls_reliability)   # LMHLS_SANITIZE, LMHLS_FUZZ

# The Python module's build (scripts/test_python.sh) can link the host libraries of a finished build tree
# instead of compiling them again: LMHLS_PREBUILT_HOST names that tree (its lmhls_prebuilt_host.cmake).
set(LMHLS_PREBUILT_HOST "" CACHE PATH "lmhls build tree whose host libraries this build links (Python module)")
if(LMHLS_PREBUILT_HOST)
  find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs features2d flann calib3d)
  find_package(CHOLMOD REQUIRED)
  find_package(SQLite3 REQUIRED)
  find_package(XRT QUIET)  # the device layer's XRT backend, when that tree was built with it
  include(${LMHLS_PREBUILT_HOST}/lmhls_prebuilt_host.cmake)
else()
  # hls/: header-only synthesizable kernels (lmhls::kernels). Included as "hls/<area>/<file>.hpp" from the
  # repository root. Vendor pragmas and loop labels are meaningless to a host compiler: their warnings are
  # off for every user of the kernels.
  add_library(lmhls_hls INTERFACE)
  target_include_directories(lmhls_hls INTERFACE ${PROJECT_SOURCE_DIR})
  target_compile_options(lmhls_hls INTERFACE -Wno-unknown-pragmas -Wno-unused-label)
  add_subdirectory(host)
endif()
include(lmhls_install)       # version header, install rules, CMake package, Python module
if(BUILD_TESTING)
  enable_testing()
  add_subdirectory(testbench)
  add_subdirectory(fuzz)
endif()
if(LMHLS_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND AND NOT LMHLS_SANITIZE)
    add_subdirectory(benchmarks)
  else()
    message(STATUS "Google Benchmark not found (or a sanitizer build): benchmarks are not built")
  endif()
endif()
