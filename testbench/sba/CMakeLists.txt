# SBA (issue 5): kernels against a dense reference, BAL input, the bundle adjuster and `lmhls ba`.
lmhls_add_test(test_sba_kernels ${CMAKE_CURRENT_SOURCE_DIR}/test_sba_kernels.cpp)
