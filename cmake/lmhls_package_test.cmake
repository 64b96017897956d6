# ctest driver (cmake -P): unpacks the hls-package tarball into a fresh directory elsewhere, proves no
# script names the source or build tree, checks the unpacked scripts against the unpacked files, and
# runs the relocated Tcl scripts against stub Vitis commands (when tclsh is there) and the package's C
# simulation of every top with the host compiler.
# Inputs (-D): LMHLS_TARBALL, LMHLS_WORK, LMHLS_CXX, LMHLS_PYTHON, LMHLS_CHECKER, LMHLS_SRC, LMHLS_BIN,
#              LMHLS_TOPS_CXX14 (,-list of the tops whose testbenches run, all C++14)
if(NOT EXISTS ${LMHLS_TARBALL})
  message(FATAL_ERROR "FAIL: ${LMHLS_TARBALL} does not exist (cmake --build <build> --target hls-package)")
endif()
file(REMOVE_RECURSE ${LMHLS_WORK})
file(MAKE_DIRECTORY ${LMHLS_WORK})
execute_process(COMMAND ${CMAKE_COMMAND} -E tar xzf ${LMHLS_TARBALL} WORKING_DIRECTORY ${LMHLS_WORK} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "FAIL: cannot unpack ${LMHLS_TARBALL}")
endif()
set(pkg ${LMHLS_WORK}/lmhls-hls)
file(GLOB_RECURSE scripts ${pkg}/vitis/*)
foreach(f IN LISTS scripts)
  file(READ ${f} text)
  foreach(tree ${LMHLS_SRC} ${LMHLS_BIN})
    string(FIND "${text}" "${tree}" at)
    if(NOT at EQUAL -1)
      message(FATAL_ERROR "FAIL: ${f} names ${tree}: the package is not relocatable")
    endif()
  endforeach()
endforeach()
execute_process(COMMAND ${LMHLS_PYTHON} ${LMHLS_CHECKER} --list ${pkg}/hls/tops/shipped_tops.txt
                        --scripts-dir ${pkg}/vitis --repo ${pkg} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "FAIL: the unpacked package's scripts do not match its files")
endif()
# The relocated Tcl scripts run (stub Vitis commands) and find every file inside the unpacked tree.
if(LMHLS_TCLSH)
  file(GLOB tcls ${pkg}/vitis/*/run_hls.tcl)
  execute_process(COMMAND ${LMHLS_PYTHON} ${LMHLS_DRYRUN} --tclsh ${LMHLS_TCLSH} --work ${LMHLS_WORK}/tcl_dryrun ${tcls}
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "FAIL: the unpacked package's Tcl scripts do not run from their new place")
  endif()
endif()
string(REPLACE "," ";" tops "${LMHLS_TOPS_CXX14}")
execute_process(COMMAND ${CMAKE_COMMAND} -E env CXX=${LMHLS_CXX} LMHLS_CSIM_STD=c++14
                        LMHLS_CSIM_BUILD=${LMHLS_WORK}/csim_build sh ${pkg}/run_csim.sh ${tops}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "FAIL: C simulation of the unpacked package (-std=c++14: ${tops})")
endif()
message(STATUS "PASS: package unpacked in ${LMHLS_WORK}, relocatable, C simulation passed")
