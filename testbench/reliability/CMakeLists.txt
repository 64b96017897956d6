# Reliability (issue 15): every CLI error path, image integrity, the common input helpers, concurrent
# writers, and short versions of the soak (scripts/soak.sh runs the long ones).
lmhls_add_test(test_reliability_units common_helpers_test.cpp image_integrity_test.cpp)
add_dependencies(test_reliability_units lmhls)
lmhls_add_test(test_error_paths error_paths_test.cpp)
add_dependencies(test_error_paths lmhls)
