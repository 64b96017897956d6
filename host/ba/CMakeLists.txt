# Bundle adjustment (issue 5): BAL I/O, visibility layout, reduced camera solvers, the LM loop, `lmhls ba`,
# and the synthetic BAL generator.
target_sources(lmhls_host PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/bal_io.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/visibility.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/reduced_solver.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/bundle_adjuster.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/hw_model.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/synthetic.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ba_report.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ba_settings.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ba_command.cpp
)

add_executable(lmhls_gen_bal ${CMAKE_CURRENT_SOURCE_DIR}/gen_bal_main.cpp)
target_link_libraries(lmhls_gen_bal PRIVATE lmhls_host)
target_compile_options(lmhls_gen_bal PRIVATE -Wall -Wextra)

# CHOLMOD (SuiteSparse, Debian libsuitesparse-dev) for --solver sparse: supernodal Cholesky of S.
find_path(LMHLS_CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(LMHLS_CHOLMOD_LIBRARY cholmod REQUIRED)
target_include_directories(lmhls_host PUBLIC ${LMHLS_CHOLMOD_INCLUDE_DIR})
target_link_libraries(lmhls_host PUBLIC ${LMHLS_CHOLMOD_LIBRARY})
