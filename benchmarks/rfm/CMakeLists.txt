add_executable(bench_rfm_csim bench_rfm_csim.cpp)
target_link_libraries(bench_rfm_csim PRIVATE lmhls_host benchmark::benchmark)
add_executable(rfm_hw_table rfm_hw_table.cpp)
target_link_libraries(rfm_hw_table PRIVATE lmhls_rfm)

# Same refinement, same objective, solved by Ceres: built only when Ceres is installed.
find_package(Ceres QUIET)
if(Ceres_FOUND)
  add_executable(rfm_vs_ceres rfm_vs_ceres.cpp)
  target_link_libraries(rfm_vs_ceres PRIVATE lmhls_rfm Ceres::ceres)
else()
  message(STATUS "Ceres not found: rfm_vs_ceres is not built")
endif()

# C interface for scripts/bench_rfm_vs_poselib.py (ctypes): lmhls_rfm (position-independent, as every
# library of this build) in one shared library.
add_library(lmhls_rfm_bench SHARED rfm_bench_capi.cpp)
target_link_libraries(lmhls_rfm_bench PRIVATE lmhls_rfm)
target_link_options(lmhls_rfm_bench PRIVATE -Wl,--no-undefined)
