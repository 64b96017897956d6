# COLMAP integration (issue 14). The model / mapping tests need nothing but lmhls; the pipeline and database
# tests run COLMAP itself (scripts/setup.sh installs it) and are registered only when `colmap` is found.
lmhls_add_test(test_colmap_model ${CMAKE_CURRENT_SOURCE_DIR}/test_colmap_model.cpp)
find_program(LMHLS_COLMAP_EXECUTABLE colmap)
if(LMHLS_COLMAP_EXECUTABLE)
  lmhls_add_test(test_colmap_pipeline ${CMAKE_CURRENT_SOURCE_DIR}/test_colmap_pipeline.cpp)
  target_compile_definitions(test_colmap_pipeline PRIVATE LMHLS_COLMAP="${LMHLS_COLMAP_EXECUTABLE}")
  if(TARGET lmhls)
    add_dependencies(test_colmap_pipeline lmhls)
  endif()
else()
  message(STATUS "colmap not found: the COLMAP pipeline tests are not built (scripts/setup.sh installs it)")
endif()
