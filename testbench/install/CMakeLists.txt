# The installed CMake package: `cmake --install` this build tree into a scratch prefix, then
# configure, build and run testbench/install/consumer against that prefix only (find_package(lmhls)).
# A sanitized build (LMHLS_SANITIZE, cmake/lmhls_reliability.cmake) installs instrumented objects: the
# consumer compiles and links with the same instrumentation, as a user of such an install would have to.
set(lmhls_consumer_flags "")
if(LMHLS_SANITIZE)
  set(lmhls_consumer_flags "-fsanitize=address,undefined -fno-sanitize-recover=all")
  if(LMHLS_FUZZ)
    string(APPEND lmhls_consumer_flags " -fsanitize=fuzzer-no-link")
  endif()
endif()
add_test(NAME install_consumer_project
  COMMAND ${CMAKE_COMMAND}
    -DLMHLS_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DLMHLS_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DLMHLS_WORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_test
    -DLMHLS_VERSION=${PROJECT_VERSION}
    -DLMHLS_CXX_COMPILER=${CMAKE_CXX_COMPILER}
    -DLMHLS_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
    -DLMHLS_GENERATOR=${CMAKE_GENERATOR}
    "-DLMHLS_CONSUMER_FLAGS=${lmhls_consumer_flags}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer_test.cmake)
set_tests_properties(install_consumer_project PROPERTIES LABELS install TIMEOUT 600)
