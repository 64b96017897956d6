# Build-time driver of the hls-<top> targets (cmake -P). Runs the vendor tool on the generated scripts of
# one top when it is on PATH, otherwise says so and where the scripts are. Never fails the build because
# the tool is absent: nothing here can run a vendor tool, and that is expected (docs/vitis_handoff.md).
#
# Inputs (-D): LMHLS_TOP, LMHLS_TCL, LMHLS_CFG, LMHLS_WORK_DIR
# LMHLS_TCL is empty for a top of the U55C's design alone: it has the kernel flow's cfg and no Tcl script.
foreach(v LMHLS_TOP LMHLS_TCL LMHLS_CFG LMHLS_WORK_DIR)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "lmhls_run_vitis.cmake: -D${v}=... is required")
  endif()
endforeach()

find_program(LMHLS_VITIS_HLS vitis_hls)
find_program(LMHLS_VPP v++)
find_program(LMHLS_VITIS_RUN vitis-run)
file(MAKE_DIRECTORY "${LMHLS_WORK_DIR}")

if(LMHLS_VITIS_HLS AND NOT LMHLS_TCL STREQUAL "")
  message(STATUS "hls-${LMHLS_TOP}: running ${LMHLS_VITIS_HLS} -f ${LMHLS_TCL} in ${LMHLS_WORK_DIR}")
  execute_process(COMMAND "${LMHLS_VITIS_HLS}" -f "${LMHLS_TCL}" WORKING_DIRECTORY "${LMHLS_WORK_DIR}"
                  RESULT_VARIABLE rc)
elseif(LMHLS_VPP AND LMHLS_VITIS_RUN)
  # Unified flow: each step a separate invocation on the same --work_dir (switches as in the Tcl
  # script), run from the cfg's directory because the cfg's paths are relative to it.
  get_filename_component(cfg_dir "${LMHLS_CFG}" DIRECTORY)
  set(work "${LMHLS_WORK_DIR}/${LMHLS_TOP}")
  set(rc 0)
  if(NOT "$ENV{LMHLS_CSIM}" STREQUAL "0")
    message(STATUS "hls-${LMHLS_TOP}: vitis-run --mode hls --csim --config ${LMHLS_CFG}")
    execute_process(COMMAND "${LMHLS_VITIS_RUN}" --mode hls --csim --config "${LMHLS_CFG}" --work_dir "${work}"
                    WORKING_DIRECTORY "${cfg_dir}" RESULT_VARIABLE rc)
  endif()
  if(rc EQUAL 0 AND NOT "$ENV{LMHLS_CSYNTH}" STREQUAL "0")
    message(STATUS "hls-${LMHLS_TOP}: v++ -c --mode hls --config ${LMHLS_CFG}")
    execute_process(COMMAND "${LMHLS_VPP}" -c --mode hls --config "${LMHLS_CFG}" --work_dir "${work}"
                    WORKING_DIRECTORY "${cfg_dir}" RESULT_VARIABLE rc)
  endif()
  if(rc EQUAL 0 AND "$ENV{LMHLS_COSIM}" STREQUAL "1")
    execute_process(COMMAND "${LMHLS_VITIS_RUN}" --mode hls --cosim --config "${LMHLS_CFG}" --work_dir "${work}"
                    WORKING_DIRECTORY "${cfg_dir}" RESULT_VARIABLE rc)
  endif()
  if(rc EQUAL 0 AND "$ENV{LMHLS_EXPORT}" STREQUAL "1")
    execute_process(COMMAND "${LMHLS_VITIS_RUN}" --mode hls --package --config "${LMHLS_CFG}" --work_dir "${work}"
                    WORKING_DIRECTORY "${cfg_dir}" RESULT_VARIABLE rc)
  endif()
else()
  message(STATUS
    "hls-${LMHLS_TOP}: Vitis HLS is not on PATH (looked for vitis_hls, and for v++ with vitis-run): "
    "nothing was synthesized.\n"
    "   Generated scripts for this top:\n"
    "     Tcl flow:     ${LMHLS_TCL}\n"
    "     unified flow: ${LMHLS_CFG}\n"
    "   On a machine with Vitis: source <Vitis>/settings64.sh, then\n"
    "     cd ${LMHLS_WORK_DIR} && vitis_hls -f ${LMHLS_TCL}   (steps: LMHLS_CSIM/CSYNTH/COSIM/EXPORT=0|1)\n"
    "   or  cd <dir of ${LMHLS_CFG}> && v++ -c --mode hls --config hls_config.cfg --work_dir ${LMHLS_TOP}\n"
    "   To move the hand-off to another machine: cmake --build <build> --target hls-package\n"
    "   (steps: see docs/vitis_handoff.md)")
  return()
endif()

if(NOT rc EQUAL 0)
  message(FATAL_ERROR "hls-${LMHLS_TOP}: the vendor tool failed (exit ${rc}); logs in ${LMHLS_WORK_DIR}")
endif()
