# Sanitizer and fuzzing builds, switched on in their own build directory (scripts/test.sh
# configures build-asan with both):
#   -DLMHLS_SANITIZE=ON  every target with AddressSanitizer + UndefinedBehaviorSanitizer; any report aborts
#                        the test (-fno-sanitize-recover). Benchmarks are not built there.
#   -DLMHLS_FUZZ=ON      (clang) the libFuzzer harnesses of fuzz/ and their short ctest runs (label `fuzz`);
#                        the host library is built with -fsanitize=fuzzer-no-link so the harnesses see
#                        coverage of the host code they call (host/CMakeLists.txt); the testbenches are not
#                        instrumented for coverage, which would only slow their build and run.
option(LMHLS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LMHLS_FUZZ "Build the libFuzzer harnesses (needs clang)" OFF)

if(LMHLS_SANITIZE)
  set(lmhls_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_compile_options(${lmhls_sanitizers})
  add_link_options(${lmhls_sanitizers})
  set(benchmark_FOUND FALSE)
endif()

if(LMHLS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "LMHLS_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  set(LMHLS_HOST_COMPILE_OPTIONS -fsanitize=fuzzer-no-link)
endif()
