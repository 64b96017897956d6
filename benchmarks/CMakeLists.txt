# Google Benchmark programs and side-by-side comparison tools. Not tests: they are built, never run by ctest.
# Each area keeps its benchmarks in benchmarks/<area>/ with its own CMakeLists.txt.
file(GLOB lmhls_bench_areas LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${lmhls_bench_areas})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
