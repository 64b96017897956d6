# COLMAP integration. The model / mapping tests need nothing but lmhls; the pipeline and database
# tests run COLMAP itself (scripts/setup.sh installs it) and are registered only when `colmap` is found.
# Every COLMAP test runs with a TMPDIR of its own that must be empty afterwards (ctest colmap.leaves_no_files):
# COLMAP's glog writes colmap.*INFO* files there unless told otherwise.
set(colmap_tmpdir ${CMAKE_CURRENT_BINARY_DIR}/tmpdir)
lmhls_tmpdir_fixture(colmap ${colmap_tmpdir})
set(colmap_tmpdir_properties ENVIRONMENT TMPDIR=${colmap_tmpdir} FIXTURES_REQUIRED colmap)
lmhls_add_test(test_colmap_model ${CMAKE_CURRENT_SOURCE_DIR}/colmap_model_test.cpp PROPERTIES ${colmap_tmpdir_properties})
find_program(LMHLS_COLMAP_EXECUTABLE colmap)
if(LMHLS_COLMAP_EXECUTABLE)
  # The CLI with the rollback tests' fault seam set (test-only: never installed).
  add_executable(lmhls_with_faults ${CMAKE_CURRENT_SOURCE_DIR}/lmhls_with_faults.cpp)
  target_link_libraries(lmhls_with_faults PRIVATE lmhls_cli)
  lmhls_add_test(test_colmap_pipeline ${CMAKE_CURRENT_SOURCE_DIR}/colmap_pipeline_test.cpp NO_PCH LABELS slow
                 PROPERTIES ${colmap_tmpdir_properties})
  target_compile_definitions(test_colmap_pipeline PRIVATE LMHLS_COLMAP="${LMHLS_COLMAP_EXECUTABLE}"
                             LMHLS_WITH_FAULTS="$<TARGET_FILE:lmhls_with_faults>")
  add_dependencies(test_colmap_pipeline lmhls_with_faults)
  if(TARGET lmhls)
    add_dependencies(test_colmap_pipeline lmhls)
  endif()
else()
  message(STATUS "colmap not found: the COLMAP pipeline tests are not built (scripts/setup.sh installs it)")
endif()
