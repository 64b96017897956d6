# Bundle adjustment benchmarks. The Ceres comparison is built only when Ceres is installed.
find_package(Ceres QUIET)
if(Ceres_FOUND)
  add_executable(lmhls_ba_vs_ceres ${CMAKE_CURRENT_SOURCE_DIR}/ba_vs_ceres.cpp)
  target_link_libraries(lmhls_ba_vs_ceres PRIVATE lmhls_host Ceres::ceres)
else()
  message(STATUS "Ceres not found: lmhls_ba_vs_ceres is not built")
endif()

if(TARGET benchmark::benchmark)
  add_executable(bench_sba ${CMAKE_CURRENT_SOURCE_DIR}/bench_sba.cpp)
  target_link_libraries(bench_sba PRIVATE lmhls_host benchmark::benchmark)
endif()
