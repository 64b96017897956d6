# The host side: one static library per component, each linking only what it needs, and the CLI on top.
#   lmhls_common  messages and exit codes, input files, atomic output files          (no dependency)
#   lmhls_device  the shipped tops from the host: buffers, C-simulation and XRT backends (XRT, optional)
#   lmhls_rfm     the RFM kernel from C++: Hartley normalisation, 8-point start, refine_fundamental(),
#                 match files, the JSON report                                         (Eigen, nlohmann_json)
#   lmhls_image   image pair -> SIFT -> matching -> robust F -> lmhls_rfm, batches     (OpenCV)
#   lmhls_ba      bundle adjustment of BAL problems: I/O, layout, solvers, the LM loop  (CHOLMOD)
#   lmhls_colmap  COLMAP databases and models, two-view verification, model BA         (SQLite; ba, image)
#   lmhls_cli     the lmhls command line over all of them                               (CLI11)
# lmhls_host is every library but the CLI (lmhls::host of the CMake package). Each component's sources
# are listed in its folder's CMakeLists.txt.
add_compile_options(${LMHLS_HOST_COMPILE_OPTIONS})  # coverage for the fuzz harnesses when LMHLS_FUZZ

# CLI11 (2.1, header-only) costs seconds per translation unit that includes it: it is parsed once, into a
# precompiled header that the command files and the tools reuse (lmhls_use_cli11).
# A precompiled header must be compiled as position-independent as its users: one for the libraries
# (-fPIC, lmhls_cli11) and one for the executables (-fPIE, lmhls_cli11_exe).
add_library(lmhls_cli11 OBJECT cli/cli11_pch.cpp)
add_library(lmhls_cli11_exe OBJECT cli/cli11_pch.cpp)
set_target_properties(lmhls_cli11_exe PROPERTIES POSITION_INDEPENDENT_CODE OFF)
target_compile_options(lmhls_cli11_exe PRIVATE -fPIE)
foreach(carrier lmhls_cli11 lmhls_cli11_exe)
  target_link_libraries(${carrier} PRIVATE CLI11::CLI11)
  target_precompile_headers(${carrier} PRIVATE <CLI/CLI.hpp>)
endforeach()
function(lmhls_use_cli11 target)
  target_link_libraries(${target} PRIVATE CLI11::CLI11)
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "EXECUTABLE")
    target_precompile_headers(${target} REUSE_FROM lmhls_cli11_exe)
  else()
    target_precompile_headers(${target} REUSE_FROM lmhls_cli11)
  endif()
endfunction()
# The tools beside the CLI (generators, renderers, the evaluation on real pairs): lmhls_add_tool(<name>
# <sources...>). A sanitizer build leaves them out unless a test depends on one.
function(lmhls_add_tool name)
  add_executable(${name} ${ARGN})
  lmhls_use_cli11(${name})
  if(LMHLS_SANITIZE)
    set_target_properties(${name} PROPERTIES EXCLUDE_FROM_ALL ON)
  endif()
endfunction()
foreach(component common device rfm image ba colmap)
  add_subdirectory(${component})
endforeach()

add_library(lmhls_host INTERFACE)
target_link_libraries(lmhls_host INTERFACE lmhls_rfm lmhls_image lmhls_ba lmhls_colmap)

add_subdirectory(cli)
add_subdirectory(tools)
