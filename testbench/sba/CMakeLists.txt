# SBA: kernels against a dense reference, BAL input, the bundle adjuster and `lmhls ba`.
lmhls_add_test(test_sba_kernels ${CMAKE_CURRENT_SOURCE_DIR}/test_sba_kernels.cpp)
lmhls_add_test(test_pcg_solve ${CMAKE_CURRENT_SOURCE_DIR}/test_pcg_solve.cpp)
lmhls_add_test(test_bal_io ${CMAKE_CURRENT_SOURCE_DIR}/test_bal_io.cpp)
lmhls_add_test(test_synthetic ${CMAKE_CURRENT_SOURCE_DIR}/test_synthetic.cpp)
lmhls_add_test(test_bundle_adjuster ${CMAKE_CURRENT_SOURCE_DIR}/test_bundle_adjuster.cpp)
lmhls_add_test(test_robust_loss ${CMAKE_CURRENT_SOURCE_DIR}/test_robust_loss.cpp)
# Memory-aware cycle model pinned on fixed layouts; packed engine against the flat one.
lmhls_add_test(test_sba_hw_model ${CMAKE_CURRENT_SOURCE_DIR}/test_sba_hw_model.cpp)
lmhls_add_test(test_ba_cli ${CMAKE_CURRENT_SOURCE_DIR}/test_ba_cli.cpp)
if(TARGET lmhls)
  add_dependencies(test_ba_cli lmhls)
endif()
