# Host library (everything but main) and the lmhls CLI. Each area adds its sources to lmhls_host from its
# own CMakeLists.txt, so areas can be developed side by side.
add_compile_options(${LMHLS_HOST_COMPILE_OPTIONS})  # coverage for the fuzz harnesses when LMHLS_FUZZ (issue 15)
add_library(lmhls_host STATIC
  common/atomic_file.cpp
  common/errors.cpp
  common/input_file.cpp
  common/terminal_text.cpp
)
target_include_directories(lmhls_host PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lmhls_host PUBLIC
  lmhls_hls Eigen3::Eigen ${OpenCV_LIBS} nlohmann_json::nlohmann_json CLI11::CLI11 Threads::Threads)
target_compile_options(lmhls_host PRIVATE -Wall -Wextra)

foreach(area rfm image ba colmap)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()

# The CLI as a function (run_cli), for the lmhls binary and the tests' fault-injecting build of it.
add_library(lmhls_cli STATIC cli/run_cli.cpp)
target_link_libraries(lmhls_cli PUBLIC lmhls_host)
target_compile_options(lmhls_cli PRIVATE -Wall -Wextra)
add_executable(lmhls cli/main.cpp)
target_link_libraries(lmhls PRIVATE lmhls_cli)
target_compile_options(lmhls PRIVATE -Wall -Wextra)

add_executable(lmhls_gen_matches tools/gen_matches.cpp)
target_link_libraries(lmhls_gen_matches PRIVATE lmhls_host)
