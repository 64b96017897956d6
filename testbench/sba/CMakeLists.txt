# SBA: kernels against a dense reference, BAL input, the bundle adjuster and `lmhls ba`.
lmhls_add_test(test_sba_kernels ${CMAKE_CURRENT_SOURCE_DIR}/sba_kernels_test.cpp)
# COLMAP's OPENCV and OPENCV_FISHEYE camera models: analytic blocks against differences, COLMAP's formulas.
lmhls_add_test(test_opencv_camera ${CMAKE_CURRENT_SOURCE_DIR}/opencv_camera_test.cpp)
lmhls_add_test(test_pcg_solve ${CMAKE_CURRENT_SOURCE_DIR}/pcg_solve_test.cpp)
lmhls_add_test(test_bal_io ${CMAKE_CURRENT_SOURCE_DIR}/bal_io_test.cpp)
lmhls_add_test(test_synthetic ${CMAKE_CURRENT_SOURCE_DIR}/synthetic_test.cpp)
lmhls_add_test(test_bundle_adjuster ${CMAKE_CURRENT_SOURCE_DIR}/bundle_adjuster_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/parallel_schur_test.cpp)
lmhls_add_test(test_free_parameters ${CMAKE_CURRENT_SOURCE_DIR}/free_parameters_test.cpp)
lmhls_add_test(test_robust_loss ${CMAKE_CURRENT_SOURCE_DIR}/robust_loss_test.cpp)
# Memory-aware cycle model pinned on fixed layouts; packed engine against the flat one.
lmhls_add_test(test_sba_hw_model ${CMAKE_CURRENT_SOURCE_DIR}/sba_hw_model_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/part_fit_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/part_model_test.cpp
               ${CMAKE_CURRENT_SOURCE_DIR}/camera_blocks_test.cpp)
lmhls_add_test(test_ba_cli ${CMAKE_CURRENT_SOURCE_DIR}/ba_cli_test.cpp)
if(TARGET lmhls)
  add_dependencies(test_ba_cli lmhls)
endif()
