# Bundle adjustment: BAL I/O, visibility layout, reduced camera solvers, the LM loop, the hardware model of
# an iteration, and the synthetic BAL generator.
find_package(CHOLMOD REQUIRED)  # cmake/FindCHOLMOD.cmake: supernodal Cholesky of S for --solver sparse
add_library(lmhls_ba STATIC
  bal_io.cpp
  visibility.cpp
  reduced_solver.cpp
  auto_solver.cpp
  free_parameters.cpp
  parallel_schur.cpp
  parallel_steps.cpp
  bundle_adjuster.cpp
  hw_model.cpp
  synthetic.cpp
  ba_report.cpp
  ba_settings.cpp
)
target_link_libraries(lmhls_ba PUBLIC lmhls_common lmhls_device lmhls_hls Eigen3::Eigen nlohmann_json::nlohmann_json
                      PRIVATE CHOLMOD::CHOLMOD)

lmhls_add_tool(lmhls_gen_bal gen_bal_main.cpp)
target_link_libraries(lmhls_gen_bal PRIVATE lmhls_ba)
