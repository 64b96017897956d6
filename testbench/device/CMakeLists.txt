lmhls_add_test(test_device fake_xclbin.cpp jacobian_top_test.cpp pcg_top_test.cpp rfm_top_test.cpp s_tile_top_test.cpp xrt_backend_test.cpp)
lmhls_add_test(test_device_cli device_cli_test.cpp fake_xclbin.cpp)
add_dependencies(test_device_cli lmhls)
