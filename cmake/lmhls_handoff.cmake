# Hand-off of the hls/ kernels to vendor HLS flows: the shipped-top list, the generated Vitis
# scripts, the hls-<top> targets and the synthesizability checks registered with ctest.
# Included by testbench/handoff/CMakeLists.txt; see docs/vitis_handoff.md.

# Vendor target: the seed's KC705 board (Kintex-7 xc7k325t, speed grade -2) at 200 MHz.
set(LMHLS_HLS_PART "xc7k325tffg900-2" CACHE STRING "FPGA part written into the generated Vitis scripts")
set(LMHLS_U55C_PLATFORM "xilinx_u55c_gen3x16_xdma_3_202210_1" CACHE STRING
    "Vitis platform of the U55C kernel-flow scripts (hls_config_u55c.cfg) and connectivity files")
set(LMHLS_HLS_CLOCK_NS "5" CACHE STRING "Clock period (ns) written into the generated Vitis scripts")
# Explicit clock uncertainty (docs/vitis_handoff.md, "Clock"): the FPU table (hls/fpu/fpu_traits.hpp) holds
# the operator latencies scheduled for a 5 ns target; the tool's default margin of 27% would make it
# schedule for 3.65 ns and pick deeper operators than the table the cycle model counts. 0.5 ns (10%) keeps
# the scheduling target at 4.5 ns and still leaves Vivado a margin for placement and routing.
set(LMHLS_HLS_CLOCK_UNCERTAINTY_NS "0.5" CACHE STRING "Clock uncertainty (ns) written into the generated Vitis scripts")
option(LMHLS_HLS_CSIM "Generated Vitis scripts run C simulation (csim_design)" ON)
option(LMHLS_HLS_CSYNTH "Generated Vitis scripts run C synthesis (csynth_design)" ON)
option(LMHLS_HLS_COSIM "Generated Vitis scripts run C/RTL co-simulation (cosim_design)" OFF)
option(LMHLS_HLS_EXPORT "Generated Vitis scripts export an IP (export_design)" OFF)
if(NOT LMHLS_HLS_CLOCK_NS MATCHES "^[0-9]+(\\.[0-9]+)?$")
  message(FATAL_ERROR "LMHLS_HLS_CLOCK_NS='${LMHLS_HLS_CLOCK_NS}' is not a clock period in ns (e.g. 5)")
endif()
if(NOT LMHLS_HLS_CLOCK_UNCERTAINTY_NS MATCHES "^[0-9]+(\\.[0-9]+)?$")
  message(FATAL_ERROR "LMHLS_HLS_CLOCK_UNCERTAINTY_NS='${LMHLS_HLS_CLOCK_UNCERTAINTY_NS}' is not a margin in ns (e.g. 0.5)")
endif()

# The checkers need only the Python standard library. /usr/bin/python3 first: the python3 on PATH of some
# machines is a separate installation (fine too, but the system one is what the rest of scripts/ uses).
if(EXISTS /usr/bin/python3)
  set(LMHLS_HANDOFF_PYTHON /usr/bin/python3)
else()
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  set(LMHLS_HANDOFF_PYTHON ${Python3_EXECUTABLE})
endif()

# The strict translation unit of the rules (docs/vitis_handoff.md): no exceptions, no RTTI, all warnings
# as errors, vendor pragmas allowed. -Wno-unused-label: every loop carries a label for the HLS tool (its
# directives and reports refer to loops by label); no label is a goto target, so GCC's -Wall would flag
# every one of them. -Wpedantic: GNU extensions (statement expressions, zero-length arrays, ...) are not
# guaranteed in a vendor front end. -std=c++14 -pedantic-errors: the language Vitis HLS documents for the
# releases the scripts claim (2020.2 onwards); every hls/ header and every top compiles under it.
set(LMHLS_HLS_STRICT_FLAGS -std=c++14 -pedantic-errors -fno-exceptions -fno-rtti -Wall -Wextra -Wpedantic -Werror
                           -Wno-unknown-pragmas -Wno-unused-label -Wvla)

set(LMHLS_HANDOFF_SCRIPTS ${PROJECT_SOURCE_DIR}/scripts)

include(${PROJECT_SOURCE_DIR}/cmake/lmhls_shipped_tops.cmake)  # lmhls_read_shipped_tops

# Writes the vendor scripts of one top into out_dir, from the templates in scripts/vitis/, for the parts
# whose design it belongs to (`parts`, a list of kc705 / u55c): run_hls.tcl and hls_config.cfg for the
# KC705, hls_config_u55c.cfg for the U55C. Every path in them is relative: the Tcl script finds the source
# root from its own location, the cfg names files relative to its directory. Sources must lie under
# PROJECT_SOURCE_DIR. An optional 11th argument gives the relative path from out_dir to the root instead
# (the hls-package tree).
function(lmhls_generate_vendor_scripts name kernel arch scalar sizes parts top_source tb_source golden_dir out_dir)
  set(LMHLS_TOP_NAME ${name})
  set(LMHLS_TOP_KERNEL ${kernel})
  set(LMHLS_TOP_ARCH ${arch})
  set(LMHLS_TOP_SCALAR ${scalar})
  set(LMHLS_TOP_SIZES ${sizes})
  string(REPLACE "," ";" parts "${parts}")
  if(ARGC GREATER 10)
    set(LMHLS_REL_ROOT ${ARGV10})
  else()
    file(RELATIVE_PATH LMHLS_REL_ROOT ${out_dir} ${PROJECT_SOURCE_DIR})
    string(REGEX REPLACE "/$" "" LMHLS_REL_ROOT "${LMHLS_REL_ROOT}")
    if(LMHLS_REL_ROOT STREQUAL "")
      set(LMHLS_REL_ROOT ".")
    endif()
  endif()
  file(RELATIVE_PATH LMHLS_TOP_SOURCE_REL ${PROJECT_SOURCE_DIR} ${top_source})
  file(RELATIVE_PATH LMHLS_TB_SOURCE_REL ${PROJECT_SOURCE_DIR} ${tb_source})
  file(RELATIVE_PATH LMHLS_GOLDEN_DIR_REL ${PROJECT_SOURCE_DIR} ${golden_dir})
  foreach(step CSIM CSYNTH COSIM EXPORT)
    if(LMHLS_HLS_${step})
      set(LMHLS_HLS_${step}_01 1)
    else()
      set(LMHLS_HLS_${step}_01 0)
    endif()
  endforeach()
  # A part the top is not of gets no script (one left by an earlier configure is removed).
  if(NOT "kc705" IN_LIST parts)
    file(REMOVE ${out_dir}/run_hls.tcl ${out_dir}/hls_config.cfg)
  endif()
  if(NOT "u55c" IN_LIST parts)
    file(REMOVE ${out_dir}/hls_config_u55c.cfg)
  endif()
  if("kc705" IN_LIST parts)
    configure_file(${LMHLS_HANDOFF_SCRIPTS}/vitis/run_hls.tcl.in ${out_dir}/run_hls.tcl @ONLY)
    # The seed's board: the Vivado IP flow (an IP for a KC705 block design).
    set(LMHLS_CFG_NAME hls_config.cfg)
    set(LMHLS_CFG_FLOW_NOTE "the Vivado IP flow for the KC705 (${LMHLS_HLS_PART})")
    set(LMHLS_CFG_TARGET "part=${LMHLS_HLS_PART}")
    set(LMHLS_CFG_FLOW_TARGET vivado)
    set(LMHLS_CFG_PACKAGE_FORMAT ip_catalog)
    configure_file(${LMHLS_HANDOFF_SCRIPTS}/vitis/hls_config.cfg.in ${out_dir}/hls_config.cfg @ONLY)
  endif()
  if("u55c" IN_LIST parts)
    # The XRT board (lmhls --part u55c): the Vitis kernel flow, a kernel object (.xo) for the platform,
    # linked by the design's connectivity file (scripts/vitis/make_connectivity.py).
    set(LMHLS_CFG_NAME hls_config_u55c.cfg)
    set(LMHLS_CFG_FLOW_NOTE "the Vitis kernel flow for the Alveo U55C (platform ${LMHLS_U55C_PLATFORM})")
    set(LMHLS_CFG_TARGET "platform=${LMHLS_U55C_PLATFORM}")
    set(LMHLS_CFG_FLOW_TARGET vitis)
    set(LMHLS_CFG_PACKAGE_FORMAT xo)
    configure_file(${LMHLS_HANDOFF_SCRIPTS}/vitis/hls_config.cfg.in ${out_dir}/hls_config_u55c.cfg @ONLY)
  endif()
endfunction()

# Registers `test` as a check that must REJECT a broken fixture with a message matching `regex`.
function(lmhls_add_reject_test test regex)
  add_test(NAME ${test}
           COMMAND ${LMHLS_HANDOFF_PYTHON} ${LMHLS_HANDOFF_SCRIPTS}/check_hls_expect_reject.py "${regex}" -- ${ARGN})
  set_tests_properties(${test} PROPERTIES LABELS "handoff;handoff_broken" TIMEOUT 120)
endfunction()

# One strict translation unit per header below `scan_dir` (include root `root`), compiled alone twice:
# as C-simulation sees it and with __SYNTHESIS__ defined, as the vendor front end sees it.
function(lmhls_add_header_tu_tests prefix root scan_dir)
  file(GLOB_RECURSE headers CONFIGURE_DEPENDS ${scan_dir}/*.hpp ${scan_dir}/*.h)
  list(SORT headers)
  foreach(h IN LISTS headers)
    file(RELATIVE_PATH rel ${root} ${h})
    string(REGEX REPLACE "[^A-Za-z0-9]" "_" id "${rel}")
    set(tu ${CMAKE_BINARY_DIR}/handoff/header_tu/${id}.cpp)
    set(content "// Generated: ${rel} must compile alone under the strict hls/ flags.\n#include \"${rel}\"\n")
    if(EXISTS ${tu})
      file(READ ${tu} old)
    else()
      set(old "")
    endif()
    if(NOT old STREQUAL content)
      file(WRITE ${tu} "${content}")
    endif()
    add_test(NAME ${prefix}_${id}
             COMMAND ${CMAKE_CXX_COMPILER} ${LMHLS_HLS_STRICT_FLAGS} -fsyntax-only -I${root} ${tu})
    add_test(NAME ${prefix}_synthesis_${id}
             COMMAND ${CMAKE_CXX_COMPILER} ${LMHLS_HLS_STRICT_FLAGS} -D__SYNTHESIS__ -fsyntax-only -I${root} ${tu})
    set_tests_properties(${prefix}_${id} ${prefix}_synthesis_${id} PROPERTIES LABELS "handoff" TIMEOUT 120)
  endforeach()
endfunction()
