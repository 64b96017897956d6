# Reliability: every CLI error path, image integrity, the common input helpers, concurrent
# writers, and short versions of the soak (scripts/soak.sh runs the long ones).
lmhls_add_test(test_reliability_units common_helpers_test.cpp image_integrity_test.cpp fuzz_findings_test.cpp)
add_dependencies(test_reliability_units lmhls)
lmhls_add_test(test_error_paths error_paths_test.cpp)
add_dependencies(test_error_paths lmhls)

# Soak of the library API (one process, memory flat after warm-up). The full run (10^4 refinements, 100
# bundle adjustments, ~12 s) runs in the normal build's ctest and in scripts/soak.sh; the sanitizer build runs
# a short one. Under ASan the allocator's quarantine
# holds freed memory on purpose, so RSS says nothing there; LeakSanitizer checks the same run for leaks at
# exit instead, and the memory bounds are not applied (soak_main.cpp detects the sanitizer).
add_executable(lmhls_soak soak_main.cpp)
target_link_libraries(lmhls_soak PRIVATE lmhls_host)
if(LMHLS_SANITIZE)
  add_test(NAME reliability.soak COMMAND lmhls_soak 1000 10)
else()
  add_test(NAME reliability.soak COMMAND lmhls_soak 10000 100)  # ~12 s on one core
endif()
set_tests_properties(reliability.soak PROPERTIES LABELS "reliability;soak;slow" TIMEOUT 600)

lmhls_add_test(test_concurrent_writers concurrent_writers_test.cpp)
add_dependencies(test_concurrent_writers lmhls)
# The batch-order test: 24 lines here; scripts/soak.sh runs it with LMHLS_BATCH_LINES=1000.
lmhls_add_test(test_batch_order batch_order_test.cpp LABELS slow)
add_dependencies(test_batch_order lmhls)
