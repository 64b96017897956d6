lmhls_add_test(test_linalg svd3x3_test.cpp solvers_test.cpp accumulator_test.cpp)
