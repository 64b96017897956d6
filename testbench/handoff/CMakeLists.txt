# Hand-off to vendor HLS flows and the synthesizability checks. Everything is driven by the one
# list hls/tops/shipped_tops.txt; see docs/vitis_handoff.md. All tests carry the ctest label "handoff"
# (ctest -L handoff); the ones proving a checker rejects a broken fixture also "handoff_broken".
include(${PROJECT_SOURCE_DIR}/cmake/lmhls_handoff.cmake)

set(handoff_dir ${CMAKE_CURRENT_SOURCE_DIR})
set(broken_dir ${CMAKE_CURRENT_SOURCE_DIR}/broken)
set(py ${LMHLS_HANDOFF_PYTHON})
set(scripts ${LMHLS_HANDOFF_SCRIPTS})

# ---------------------------------------------------------------------------------------------------
# Per shipped top: generated vendor scripts, hls-<top> target, C-simulation testbench, call-graph check.
lmhls_read_shipped_tops(${LMHLS_SHIPPED_TOPS_FILE} LMHLS_TOP)
set(handoff_scripts_dir ${CMAKE_BINARY_DIR}/handoff/vitis)
option(LMHLS_HANDOFF_SANITIZE "Also run every hand-off testbench under AddressSanitizer + UBSan" ON)
set(lmhls_sanitize_flags -O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=all)
foreach(top IN LISTS LMHLS_TOP_NAMES)
  set(top_src ${PROJECT_SOURCE_DIR}/hls/tops/${top}.cpp)
  set(tb_src ${handoff_dir}/tb_${top}.cpp)
  set(golden ${PROJECT_SOURCE_DIR}/data/golden/${top})
  set(out ${handoff_scripts_dir}/${top})
  string(REPLACE ";" "," top_parts "${LMHLS_TOP_${top}_PARTS}")
  lmhls_generate_vendor_scripts(${top} ${LMHLS_TOP_${top}_KERNEL} ${LMHLS_TOP_${top}_ARCH}
                                ${LMHLS_TOP_${top}_SCALAR} ${LMHLS_TOP_${top}_SIZES} ${top_parts} ${top_src} ${tb_src}
                                ${golden} ${out})
  # The KC705's Tcl and IP-flow cfg where the top is of its design, else the U55C's kernel-flow cfg alone.
  if("kc705" IN_LIST LMHLS_TOP_${top}_PARTS)
    set(vendor_tcl ${out}/run_hls.tcl)
    set(vendor_cfg ${out}/hls_config.cfg)
  else()
    set(vendor_tcl "")
    set(vendor_cfg ${out}/hls_config_u55c.cfg)
  endif()
  add_custom_target(hls-${top}
    COMMAND ${CMAKE_COMMAND} -DLMHLS_TOP=${top} "-DLMHLS_TCL=${vendor_tcl}" -DLMHLS_CFG=${vendor_cfg}
            -DLMHLS_WORK_DIR=${out}/work -P ${PROJECT_SOURCE_DIR}/cmake/lmhls_run_vitis.cmake
    COMMENT "Vitis HLS hand-off of ${top}"
    USES_TERMINAL VERBATIM)

  if(NOT EXISTS ${top_src} OR NOT EXISTS ${tb_src})
    # The scripts test below reports it; a missing file must not break everyone's configure.
    message(WARNING "hand-off: top ${top} is listed but ${top_src} or ${tb_src} is missing")
    continue()
  endif()
  add_executable(handoff_tb_${top} ${tb_src} ${top_src})
  target_link_libraries(handoff_tb_${top} PRIVATE lmhls_hls lmhls_testbench_common)
  target_compile_definitions(handoff_tb_${top} PRIVATE LMHLS_COUNT_ALLOCATIONS=1 LMHLS_GOLDEN_DIR="${golden}")
  # C simulation against the golden data; also the zero-heap check (counted around the top call).
  add_test(NAME handoff_csim_${top} COMMAND handoff_tb_${top} ${golden})
  # As the unified flow runs it: csim.argv relative to the cfg's folder, csim.exe in <work_dir>/hls/csim/build.
  set(nested ${CMAKE_BINARY_DIR}/handoff/nested_csim/${top})
  add_test(NAME handoff_csim_nested_${top}
           COMMAND sh -c "rm -rf '${nested}' && mkdir -p '${nested}/${top}/hls/csim/build' && cp -r '${golden}' '${nested}/golden' && cd '${nested}/${top}/hls/csim/build' && '$<TARGET_FILE:handoff_tb_${top}>' golden")
  set_tests_properties(handoff_csim_nested_${top} PROPERTIES LABELS handoff TIMEOUT 120
                       PASS_REGULAR_EXPRESSION "golden data: \\.\\./\\.\\./\\.\\./\\.\\./golden .*PASSED"
                       FAIL_REGULAR_EXPRESSION "FAIL")
  # No recursion, no VLA/alloca, bounded static stack (bound from the list).
  add_test(NAME handoff_callgraph_${top}
           COMMAND ${py} ${scripts}/check_hls_callgraph.py --cxx ${CMAKE_CXX_COMPILER} --top ${top}
                   --stack-bound ${LMHLS_TOP_${top}_STACK} --work ${CMAKE_BINARY_DIR}/handoff/callgraph
                   ${top_src} -- ${LMHLS_HLS_STRICT_FLAGS} -I${PROJECT_SOURCE_DIR})
  if(LMHLS_HANDOFF_SANITIZE)
    # The same testbench under AddressSanitizer + UBSan: reads/writes past an m_axi array (the testbench
    # arrays are exactly the declared bundle depths), signed overflow, bad shifts, out-of-bounds indices.
    # The allocation counter replaces malloc and cannot be combined with ASan; the plain build counts.
    add_executable(handoff_tb_sanitize_${top} ${tb_src} ${top_src})
    target_link_libraries(handoff_tb_sanitize_${top} PRIVATE lmhls_hls)
    target_compile_options(handoff_tb_sanitize_${top} PRIVATE ${lmhls_sanitize_flags})
    target_link_options(handoff_tb_sanitize_${top} PRIVATE ${lmhls_sanitize_flags})
    target_compile_definitions(handoff_tb_sanitize_${top} PRIVATE LMHLS_GOLDEN_DIR="${golden}")
    add_test(NAME handoff_sanitize_${top} COMMAND handoff_tb_sanitize_${top} ${golden})
    set_tests_properties(handoff_sanitize_${top} PROPERTIES LABELS "handoff" TIMEOUT 300)
  endif()
  # The instantiated kernel under the strict flags at -O2 too: the optimiser's analyses add warnings
  # (-Warray-bounds, -Wmaybe-uninitialized, -Wstringop-overflow) that -O0 cannot see.
  file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/handoff/strict_o2)
  add_test(NAME handoff_strict_O2_${top}
           COMMAND ${CMAKE_CXX_COMPILER} ${LMHLS_HLS_STRICT_FLAGS} -O2 -I${PROJECT_SOURCE_DIR} -c ${top_src}
                   -o ${CMAKE_BINARY_DIR}/handoff/strict_o2/${top}.o)
  set_tests_properties(handoff_csim_${top} handoff_callgraph_${top} handoff_strict_O2_${top}
                       PROPERTIES LABELS "handoff" TIMEOUT 300)
endforeach()

# ---------------------------------------------------------------------------------------------------
# Port demand, the memory-aware model, the relocatable package.
# Static m_axi check (docs/vitis_handoff.md "Port demand"): every shipped top's bundles carry at most one
# word per clock at the IIs their loops ask for (the RFM tops read one 512-bit match word per clock in
# LoadMatches).
# The tops are generated from shipped_tops.txt and one template per kind (scripts/generate_tops.py): the
# committed files are what the list and the templates give, byte for byte; a hand edit is rejected.
add_test(NAME handoff_tops_generated COMMAND ${py} ${scripts}/generate_tops.py --list ${LMHLS_SHIPPED_TOPS_FILE} --check)
set_tests_properties(handoff_tops_generated PROPERTIES LABELS "handoff" TIMEOUT 60)
lmhls_add_reject_test(handoff_reject_tops_edited "rfm_lm_seed_float_m1024.hpp differs from what"
  ${py} ${scripts}/generate_tops.py --list ${CMAKE_CURRENT_SOURCE_DIR}/broken/tops/list.txt --check)
set(lmhls_ports_waived)
add_test(NAME handoff_port_demand
         COMMAND ${py} ${scripts}/check_hls_ports.py --list ${LMHLS_SHIPPED_TOPS_FILE}
                 --tops-dir ${PROJECT_SOURCE_DIR}/hls/tops --hls ${PROJECT_SOURCE_DIR}/hls ${lmhls_ports_waived})
set_tests_properties(handoff_port_demand PROPERTIES LABELS "handoff" TIMEOUT 120)
set(ports_dir ${CMAKE_CURRENT_SOURCE_DIR}/broken/ports)
set(ports_check ${py} ${scripts}/check_hls_ports.py --list ${ports_dir}/ports_broken.txt --tops-dir ${ports_dir}
                --hls ${ports_dir}/hls)
lmhls_add_reject_test(handoff_reject_ports_overdemand
  "sba_overdemand_float_c1: bundle gmem_blk is asked for 54 words of 32 bits per 2 clocks" ${ports_check})
lmhls_add_reject_test(handoff_reject_ports_device_bytes
  "sba_devicebytes_float_c1: kDeviceBytes = 6912 but the m_axi ports address 13824 bytes" ${ports_check})
lmhls_add_reject_test(handoff_reject_ports_width
  "sba_badwidth_float_c1: bundle gmem_blk declares 512 bits but port y is float" ${ports_check})
lmhls_add_reject_test(handoff_reject_ports_undeclared
  "sba_undeclared_float_c1: bundle gmem_w has no 'constexpr int kAxiBits_gmem_w'" ${ports_check})
lmhls_add_reject_test(handoff_reject_ports_wrong_ii
  "sba_wrongii_float_c1: bundle gmem_blk: kAxiII_gmem_blk_FixtureTerms = 4 but loop FixtureTerms" ${ports_check})
lmhls_add_reject_test(handoff_reject_ports_no_latency
  "sba_wrongii_float_c1: m_axi port w declares no latency=" ${ports_check})
lmhls_add_reject_test(handoff_reject_ports_shared_bundle
  "sba_wrongii_float_c1: bundle gmem_blk carries ports y, w" ${ports_check})
# The waiver cannot outlive the fix: a fitting top named by --expect-violation is rejected.
lmhls_add_reject_test(handoff_reject_ports_stale_waiver "sba_stile_ii4_float_c64: expected to violate"
  ${py} ${scripts}/check_hls_ports.py --list ${LMHLS_SHIPPED_TOPS_FILE} --tops-dir ${PROJECT_SOURCE_DIR}/hls/tops
  --hls ${PROJECT_SOURCE_DIR}/hls ${lmhls_ports_waived} --expect-violation sba_stile_ii4_float_c64)
# Scripts with the mistakes the checker exists for (absolute paths, unconditional -reset, C++17, default clock uncertainty).
set(static_scripts ${CMAKE_CURRENT_SOURCE_DIR}/broken/scripts_static)
set(static_check ${py} ${scripts}/check_hls_vendor_scripts.py --list ${static_scripts}/list.txt
                 --scripts-dir ${static_scripts} --repo ${PROJECT_SOURCE_DIR})
lmhls_add_reject_test(handoff_reject_scripts_absolute "run_hls.tcl holds the absolute path" ${static_check})
lmhls_add_reject_test(handoff_reject_scripts_reset "'open_solution -reset' outside the reset switch" ${static_check})
lmhls_add_reject_test(handoff_reject_scripts_cxx17 "kernel_flags does not compile as C\\+\\+14" ${static_check})
lmhls_add_reject_test(handoff_reject_scripts_uncertainty "does not set the clock uncertainty" ${static_check})
# The generated Tcl scripts run under tclsh against stub Vitis commands: three separate invocations
# (synthesis, cosim only, export only) reset only in the first; every path resolves.
find_program(LMHLS_TCLSH NAMES tclsh tclsh8.6)
if(LMHLS_TCLSH)
  set(tcl_scripts)
  foreach(top IN LISTS LMHLS_TOP_NAMES)
    if("kc705" IN_LIST LMHLS_TOP_${top}_PARTS)  # the U55C's tops have the kernel flow's cfg alone
      list(APPEND tcl_scripts ${handoff_scripts_dir}/${top}/run_hls.tcl)
    endif()
  endforeach()
  add_test(NAME handoff_tcl_dryrun
           COMMAND ${py} ${scripts}/check_hls_tcl_dryrun.py --tclsh ${LMHLS_TCLSH}
                   --work ${CMAKE_BINARY_DIR}/handoff/tcl_dryrun ${tcl_scripts})
  set_tests_properties(handoff_tcl_dryrun PROPERTIES LABELS "handoff" TIMEOUT 120)
  lmhls_add_reject_test(handoff_reject_tcl_dryrun_reset "cosim-only run: .* would delete the synthesized solution"
    ${py} ${scripts}/check_hls_tcl_dryrun.py --tclsh ${LMHLS_TCLSH} --work ${CMAKE_BINARY_DIR}/handoff/tcl_dryrun_broken
    ${static_scripts}/sba_stile_ii3_float_c64/run_hls.tcl)
else()
  message(WARNING "tclsh not found (scripts/setup.sh installs tcl): handoff_tcl_dryrun is not registered")
endif()
# Relocatable package: sources, golden data, relative-path scripts, README, C-sim runner.
set(pkg_scripts_dir ${CMAKE_BINARY_DIR}/handoff/package_vitis)
set(pkg_inputs)
foreach(top IN LISTS LMHLS_TOP_NAMES)
  string(REPLACE ";" "," top_parts "${LMHLS_TOP_${top}_PARTS}")
  lmhls_generate_vendor_scripts(${top} ${LMHLS_TOP_${top}_KERNEL} ${LMHLS_TOP_${top}_ARCH}
                                ${LMHLS_TOP_${top}_SCALAR} ${LMHLS_TOP_${top}_SIZES} ${top_parts}
                                ${PROJECT_SOURCE_DIR}/hls/tops/${top}.cpp ${handoff_dir}/tb_${top}.cpp
                                ${PROJECT_SOURCE_DIR}/data/golden/${top} ${pkg_scripts_dir}/${top} "../..")
  if("kc705" IN_LIST LMHLS_TOP_${top}_PARTS)
    list(APPEND pkg_inputs ${pkg_scripts_dir}/${top}/run_hls.tcl ${pkg_scripts_dir}/${top}/hls_config.cfg)
  endif()
  if("u55c" IN_LIST LMHLS_TOP_${top}_PARTS)
    list(APPEND pkg_inputs ${pkg_scripts_dir}/${top}/hls_config_u55c.cfg)
  endif()
  list(APPEND pkg_inputs ${handoff_dir}/tb_${top}.cpp ${PROJECT_SOURCE_DIR}/data/golden/${top}/input.txt
       ${PROJECT_SOURCE_DIR}/data/golden/${top}/expected.txt)
endforeach()
# The v++ link configurations of the designs on the U55C (one xclbin each: the SBA tops of a precision),
# every bundle on the HBM pseudo channel the model assumes (scripts/vitis/make_connectivity.py),
# beside the per-top scripts and in the package.
set(lmhls_connectivity_files)
set(lmhls_top_sources)
foreach(top IN LISTS LMHLS_TOP_NAMES)
  list(APPEND lmhls_top_sources ${PROJECT_SOURCE_DIR}/hls/tops/${top}.cpp)
endforeach()
foreach(design sba_double sba_float)
  foreach(dir ${handoff_scripts_dir} ${pkg_scripts_dir})
    set(cfg ${dir}/connectivity_u55c_${design}.cfg)
    add_custom_command(OUTPUT ${cfg}
      COMMAND ${py} ${scripts}/vitis/make_connectivity.py --tops ${LMHLS_SHIPPED_TOPS_FILE} --root ${PROJECT_SOURCE_DIR}
              --design ${design} --part u55c -o ${cfg}
      DEPENDS ${scripts}/vitis/make_connectivity.py ${scripts}/hls_source_lib.py ${LMHLS_SHIPPED_TOPS_FILE}
              ${lmhls_top_sources}
      COMMENT "U55C connectivity of the ${design} design" VERBATIM)
    list(APPEND lmhls_connectivity_files ${cfg})
  endforeach()
endforeach()
add_custom_target(hls-connectivity ALL DEPENDS ${lmhls_connectivity_files})
lmhls_add_test(test_handoff_connectivity ${CMAKE_CURRENT_SOURCE_DIR}/connectivity_test.cpp)
add_dependencies(test_handoff_connectivity hls-connectivity)
list(APPEND pkg_inputs ${lmhls_connectivity_files})
string(REPLACE ";" ", " LMHLS_PACKAGE_TOPS "${LMHLS_TOP_NAMES}")
list(LENGTH LMHLS_TOP_NAMES LMHLS_PACKAGE_TOPS_COUNT)
configure_file(${scripts}/vitis/package_README.md.in ${CMAKE_BINARY_DIR}/handoff/package_README.md @ONLY)
file(GLOB_RECURSE pkg_hls CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/hls/*)
file(GLOB pkg_tb_headers CONFIGURE_DEPENDS ${handoff_dir}/*.hpp)
set(pkg_tarball ${CMAKE_BINARY_DIR}/lmhls-hls-package.tar.gz)
string(REPLACE ";" "," pkg_tops "${LMHLS_TOP_NAMES}")
add_custom_command(OUTPUT ${pkg_tarball}
  COMMAND ${CMAKE_COMMAND} -DLMHLS_SRC=${PROJECT_SOURCE_DIR} -DLMHLS_STAGE=${CMAKE_BINARY_DIR}/handoff/package
          -DLMHLS_OUT=${pkg_tarball} -DLMHLS_TOPS=${pkg_tops} -DLMHLS_PKG_SCRIPTS=${pkg_scripts_dir}
          -DLMHLS_PKG_README=${CMAKE_BINARY_DIR}/handoff/package_README.md
          -P ${PROJECT_SOURCE_DIR}/cmake/lmhls_package.cmake
  DEPENDS ${pkg_inputs} ${pkg_hls} ${pkg_tb_headers} ${scripts}/vitis/run_csim.sh
          ${CMAKE_BINARY_DIR}/handoff/package_README.md ${PROJECT_SOURCE_DIR}/cmake/lmhls_package.cmake
  COMMENT "hand-off package ${pkg_tarball}" VERBATIM)
add_custom_target(hls-package ALL DEPENDS ${pkg_tarball})
# Unpacked elsewhere, it runs its own C simulation with the host compiler; every testbench is C++14.
set(pkg_tops14 ${LMHLS_TOP_NAMES})
string(REPLACE ";" "," pkg_tops14 "${pkg_tops14}")
add_test(NAME handoff_package_csim
         COMMAND ${CMAKE_COMMAND} -DLMHLS_TARBALL=${pkg_tarball} -DLMHLS_WORK=${CMAKE_BINARY_DIR}/handoff/package_test
                 -DLMHLS_CXX=${CMAKE_CXX_COMPILER} -DLMHLS_PYTHON=${py}
                 -DLMHLS_CHECKER=${scripts}/check_hls_vendor_scripts.py -DLMHLS_SRC=${PROJECT_SOURCE_DIR}
                 -DLMHLS_BIN=${CMAKE_BINARY_DIR} -DLMHLS_TOPS_CXX14=${pkg_tops14}
                 -DLMHLS_TCLSH=${LMHLS_TCLSH} -DLMHLS_DRYRUN=${scripts}/check_hls_tcl_dryrun.py
                 -P ${PROJECT_SOURCE_DIR}/cmake/lmhls_package_test.cmake)
set_tests_properties(handoff_package_csim PROPERTIES LABELS "handoff" TIMEOUT 600)

# All tops in one go (one vendor run after the other), and a one-line configure summary.
set(hls_targets)
foreach(top IN LISTS LMHLS_TOP_NAMES)
  list(APPEND hls_targets hls-${top})
endforeach()
add_custom_target(hls-all DEPENDS ${hls_targets})
find_program(LMHLS_VITIS_HLS_AT_CONFIGURE NAMES vitis_hls v++)
list(LENGTH LMHLS_TOP_NAMES n_tops)
if(LMHLS_VITIS_HLS_AT_CONFIGURE)
  message(STATUS "hand-off: ${n_tops} tops, Vitis scripts in ${handoff_scripts_dir}; vendor tool ${LMHLS_VITIS_HLS_AT_CONFIGURE}")
else()
  message(STATUS "hand-off: ${n_tops} tops, Vitis scripts in ${handoff_scripts_dir}; no vendor tool on PATH "
                 "(targets hls-<top> / hls-all will say so)")
endif()

# Golden-data generator (scripts/make_handoff_golden.sh writes data/golden/ with it).
add_executable(lmhls_handoff_golden golden/make_golden.cpp)
target_link_libraries(lmhls_handoff_golden PRIVATE Eigen3::Eigen)
# The committed golden data is exactly what the generator writes (not stale, not hand-edited).
add_test(NAME handoff_golden_reproducible
         COMMAND ${py} ${scripts}/check_hls_golden.py --tool $<TARGET_FILE:lmhls_handoff_golden>
                 --list ${LMHLS_SHIPPED_TOPS_FILE} --golden ${PROJECT_SOURCE_DIR}/data/golden
                 --work ${CMAKE_BINARY_DIR}/handoff/golden_regenerated)
set_tests_properties(handoff_golden_reproducible PROPERTIES LABELS "handoff" TIMEOUT 300)

# ---------------------------------------------------------------------------------------------------
# Checks over the whole hls/ tree (re-globbed at every build: new headers are picked up).
lmhls_add_header_tu_tests(handoff_header ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/hls)
add_test(NAME handoff_hls_includes
         COMMAND ${py} ${scripts}/check_hls_headers.py --root ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/hls)
add_test(NAME handoff_hls_loops COMMAND ${py} ${scripts}/check_hls_loops.py ${PROJECT_SOURCE_DIR}/hls)
add_test(NAME handoff_hls_pragmas COMMAND ${py} ${scripts}/check_hls_pragmas.py ${PROJECT_SOURCE_DIR}/hls)
add_test(NAME handoff_vendor_scripts
         COMMAND ${py} ${scripts}/check_hls_vendor_scripts.py --list ${LMHLS_SHIPPED_TOPS_FILE}
                 --scripts-dir ${handoff_scripts_dir} --repo ${PROJECT_SOURCE_DIR})
set_tests_properties(handoff_hls_includes handoff_hls_loops handoff_hls_pragmas handoff_vendor_scripts
                     PROPERTIES LABELS "handoff" TIMEOUT 120)

# ---------------------------------------------------------------------------------------------------
# Each checker must reject its deliberately broken fixture, for the expected reason.
set(strict_tu ${CMAKE_CXX_COMPILER} ${LMHLS_HLS_STRICT_FLAGS} -fsyntax-only -I${broken_dir}/headers)
foreach(h throws uses_rtti unused_warning vla gnu_extension)  # one generated TU per broken header, as for hls/
  file(WRITE ${CMAKE_BINARY_DIR}/handoff/broken_tu/${h}.cpp "#include \"hls/broken/${h}.hpp\"\n")
endforeach()
set(broken_tu ${CMAKE_BINARY_DIR}/handoff/broken_tu)
# (1) strict translation unit and include/construct rules
lmhls_add_reject_test(handoff_reject_header_include "#include <vector> is not allowed"
  ${py} ${scripts}/check_hls_headers.py --root ${broken_dir}/headers ${broken_dir}/headers/hls/broken/uses_vector.hpp)
lmhls_add_reject_test(handoff_reject_header_host_include "kernels include only hls/ headers"
  ${py} ${scripts}/check_hls_headers.py --root ${broken_dir}/headers ${broken_dir}/headers/hls/broken/includes_host.hpp)
lmhls_add_reject_test(handoff_reject_header_virtual "'virtual': virtual functions"
  ${py} ${scripts}/check_hls_headers.py --root ${broken_dir}/headers ${broken_dir}/headers/hls/broken/uses_virtual.hpp)
lmhls_add_reject_test(handoff_reject_header_new "'new' allocates"
  ${py} ${scripts}/check_hls_headers.py --root ${broken_dir}/headers ${broken_dir}/headers/hls/broken/uses_new.hpp)
lmhls_add_reject_test(handoff_reject_tu_exceptions "exception handling disabled"
  ${strict_tu} ${broken_tu}/throws.cpp)
lmhls_add_reject_test(handoff_reject_tu_rtti "fno-rtti"
  ${strict_tu} ${broken_tu}/uses_rtti.cpp)
lmhls_add_reject_test(handoff_reject_tu_warning "Werror=unused-variable"
  ${strict_tu} ${broken_tu}/unused_warning.cpp)
# (-pedantic-errors reports ISO violations as [-Wvla] / [-Wpedantic] errors, plain -Werror as [-Werror=...])
lmhls_add_reject_test(handoff_reject_tu_vla "variable length array.*\\[-W(error=)?vla\\]"
  ${strict_tu} ${broken_tu}/vla.cpp)
lmhls_add_reject_test(handoff_reject_tu_gnu_extension "\\[-W(error=)?pedantic\\]"
  ${strict_tu} ${broken_tu}/gnu_extension.cpp)
# (2) call graph: recursion, VLA / alloca, stack bound, external calls
set(cg ${py} ${scripts}/check_hls_callgraph.py --cxx ${CMAKE_CXX_COMPILER} --stack-bound 65536
       --work ${CMAKE_BINARY_DIR}/handoff/callgraph_broken)
set(cg_flags -- ${LMHLS_HLS_STRICT_FLAGS} -I${PROJECT_SOURCE_DIR})
lmhls_add_reject_test(handoff_reject_callgraph_recursion "recursion: .*broken_tree_sum"
  ${cg} --top broken_recursive_top ${broken_dir}/callgraph/recursive_top.cpp ${cg_flags})
lmhls_add_reject_test(handoff_reject_callgraph_alloca "stack usage might be unbounded"
  ${cg} --top broken_alloca_top ${broken_dir}/callgraph/alloca_top.cpp ${cg_flags})
lmhls_add_reject_test(handoff_reject_callgraph_vla "variable length array"
  ${cg} --top broken_vla_top ${broken_dir}/callgraph/vla_top.cpp ${cg_flags})
lmhls_add_reject_test(handoff_reject_callgraph_stack "deepest call path needs [0-9]+ bytes"
  ${cg} --top broken_big_stack_top ${broken_dir}/callgraph/big_stack_top.cpp ${cg_flags})
lmhls_add_reject_test(handoff_reject_callgraph_indirect "indirect call \\(function pointer or virtual\\)"
  ${cg} --top broken_indirect_top ${broken_dir}/callgraph/indirect_call_top.cpp ${cg_flags})
lmhls_add_reject_test(handoff_reject_callgraph_malloc "calls external function 'void\\* malloc"
  ${cg} --top broken_malloc_top ${broken_dir}/callgraph/calls_malloc_top.cpp ${cg_flags})
# (3) heap: the same harness rejects a top that allocates
add_executable(handoff_broken_heap_tb ${broken_dir}/heap/tb_broken_heap_top.cpp ${broken_dir}/heap/heap_top.cpp)
target_link_libraries(handoff_broken_heap_tb PRIVATE lmhls_hls lmhls_testbench_common)
target_compile_definitions(handoff_broken_heap_tb PRIVATE LMHLS_COUNT_ALLOCATIONS=1)
lmhls_add_reject_test(handoff_reject_heap "FAIL: no heap allocation during the top call \\([1-9]"
  $<TARGET_FILE:handoff_broken_heap_tb>)
# (4) loop labels, trip counts, pragma names and options
lmhls_add_reject_test(handoff_reject_loop_label "'for' loop has no label"
  ${py} ${scripts}/check_hls_loops.py ${broken_dir}/loops/unlabeled_loop.hpp)
lmhls_add_reject_test(handoff_reject_loop_tripcount "loop DotTerms has a runtime bound \\(n\\)"
  ${py} ${scripts}/check_hls_loops.py ${broken_dir}/loops/missing_tripcount.hpp)
lmhls_add_reject_test(handoff_reject_loop_nested_tripcount "loop ScaleRows has a runtime bound \\(rows\\)"
  ${py} ${scripts}/check_hls_loops.py ${broken_dir}/loops/nested_tripcount_only.hpp)
lmhls_add_reject_test(handoff_reject_loop_stray_pragma "'#pragma HLS LOOP_TRIPCOUNT' is not inside a loop body"
  ${py} ${scripts}/check_hls_loops.py ${broken_dir}/loops/tripcount_above_loop.hpp)
lmhls_add_reject_test(handoff_reject_pragma_name "unknown pragma '#pragma HLS PIPELIEN'"
  ${py} ${scripts}/check_hls_pragmas.py ${broken_dir}/pragmas/misspelled_pragma.hpp)
lmhls_add_reject_test(handoff_reject_pragma_namespace "unknown '#pragma HSL' \\(did you mean 'HLS'\\?\\)"
  ${py} ${scripts}/check_hls_pragmas.py ${broken_dir}/pragmas/misspelled_namespace.hpp)
lmhls_add_reject_test(handoff_reject_pragma_option "unknown option 'factr'"
  ${py} ${scripts}/check_hls_pragmas.py ${broken_dir}/pragmas/unknown_option.hpp)
lmhls_add_reject_test(handoff_reject_pragma_value "type=cycle is not one of"
  ${py} ${scripts}/check_hls_pragmas.py ${broken_dir}/pragmas/bad_option_value.hpp)
lmhls_add_reject_test(handoff_reject_pragma_removed "RESOURCE': removed from Vitis HLS"
  ${py} ${scripts}/check_hls_pragmas.py ${broken_dir}/pragmas/removed_pragma.hpp)
lmhls_add_reject_test(handoff_reject_pragma_rotating_dependence "dependence variable=acc' on rotating lanes"
  ${py} ${scripts}/check_hls_pragmas.py ${broken_dir}/pragmas/dependence_on_rotating_lanes.hpp)
# (5) generated scripts naming missing files / tops / sizes: generated from a broken list with the same
#     templates, then checked.
set(broken_scripts_dir ${CMAKE_BINARY_DIR}/handoff/vitis_broken)
set(broken_list ${broken_dir}/scripts/shipped_tops_broken.txt)
lmhls_read_shipped_tops(${broken_list} LMHLS_BROKEN_TOP)
foreach(top IN LISTS LMHLS_BROKEN_TOP_NAMES)
  set(src ${PROJECT_SOURCE_DIR}/hls/tops/${top}.cpp)
  if(EXISTS ${broken_dir}/scripts/${top}.cpp)
    set(src ${broken_dir}/scripts/${top}.cpp)  # a fixture top that exists but is not thin
  endif()
  string(REPLACE ";" "," top_parts "${LMHLS_BROKEN_TOP_${top}_PARTS}")
  lmhls_generate_vendor_scripts(${top} ${LMHLS_BROKEN_TOP_${top}_KERNEL} ${LMHLS_BROKEN_TOP_${top}_ARCH}
                                ${LMHLS_BROKEN_TOP_${top}_SCALAR} ${LMHLS_BROKEN_TOP_${top}_SIZES} ${top_parts}
                                ${src} ${handoff_dir}/tb_${top}.cpp
                                ${PROJECT_SOURCE_DIR}/data/golden/${top} ${broken_scripts_dir}/${top})
endforeach()
lmhls_add_reject_test(handoff_reject_scripts_missing_file "rfm_lm_ghost_float_m64: run_hls.tcl adds .*does not exist"
  ${py} ${scripts}/check_hls_vendor_scripts.py --list ${broken_list} --scripts-dir ${broken_scripts_dir}
  --repo ${PROJECT_SOURCE_DIR})
lmhls_add_reject_test(handoff_reject_scripts_missing_top "rfm_lm_ghost_float_m64: no synthesis source .* defines"
  ${py} ${scripts}/check_hls_vendor_scripts.py --list ${broken_list} --scripts-dir ${broken_scripts_dir}
  --repo ${PROJECT_SOURCE_DIR})
foreach(case "mixes depths 32, 9" "'#pragma HLS PIPELINE' in the top" "argument 'scale' of the top has no INTERFACE")
  string(REGEX REPLACE "[^a-z]+" "_" id "${case}")
  string(REGEX REPLACE "^_+|_+$" "" id "${id}")
  lmhls_add_reject_test(handoff_reject_scripts_thin_${id} "rfm_lm_fat_float_m8: .*${case}"
    ${py} ${scripts}/check_hls_vendor_scripts.py --list ${broken_list} --scripts-dir ${broken_scripts_dir}
    --repo ${PROJECT_SOURCE_DIR})
endforeach()
lmhls_add_reject_test(handoff_reject_scripts_size "does not define 'constexpr int kMaxMatches = 512;'"
  ${py} ${scripts}/check_hls_vendor_scripts.py --list ${broken_list} --scripts-dir ${broken_scripts_dir}
  --repo ${PROJECT_SOURCE_DIR})
# golden data: a hand-edited expected value is caught (same generator run, one top compared)
lmhls_add_reject_test(handoff_reject_golden_edited "rfm_lm_seed_float_m1024/expected.txt: 'cost_ref'\\[0\\]"
  ${py} ${scripts}/check_hls_golden.py --tool $<TARGET_FILE:lmhls_handoff_golden> --list ${LMHLS_SHIPPED_TOPS_FILE}
  --golden ${broken_dir}/golden --work ${CMAKE_BINARY_DIR}/handoff/golden_regenerated_broken
  --only rfm_lm_seed_float_m1024)
# the C-simulation testbench itself fails against that edited reference (its comparisons can fail)
if(TARGET handoff_tb_rfm_lm_seed_float_m1024)
  lmhls_add_reject_test(handoff_reject_csim_wrong_golden "FAIL: cost at the kernel's F equals the reference minimum"
    $<TARGET_FILE:handoff_tb_rfm_lm_seed_float_m1024> ${broken_dir}/golden/rfm_lm_seed_float_m1024)
endif()
# strict -O2 compile: an off-by-one only the optimiser sees (the -O0 call-graph compile accepts it)
lmhls_add_reject_test(handoff_reject_strict_O2_bounds "iteration 9 invokes undefined behavior"
  ${CMAKE_CXX_COMPILER} ${LMHLS_HLS_STRICT_FLAGS} -O2 -c ${broken_dir}/optimised/out_of_bounds_top.cpp
  -o ${CMAKE_BINARY_DIR}/handoff/strict_o2/broken_bounds_top.o)
# sanitizer build: an out-of-bounds read through a top-level array argument
if(LMHLS_HANDOFF_SANITIZE)
  add_executable(handoff_broken_oob_tb ${broken_dir}/sanitize/tb_broken_oob_top.cpp ${broken_dir}/sanitize/oob_top.cpp)
  target_link_libraries(handoff_broken_oob_tb PRIVATE lmhls_hls)
  target_compile_options(handoff_broken_oob_tb PRIVATE ${lmhls_sanitize_flags})
  target_link_options(handoff_broken_oob_tb PRIVATE ${lmhls_sanitize_flags})
  lmhls_add_reject_test(handoff_reject_sanitize_oob "AddressSanitizer: global-buffer-overflow"
    $<TARGET_FILE:handoff_broken_oob_tb>)
endif()

# ---------------------------------------------------------------------------------------------------
# ... and accept valid code that is easy to get wrong (testbench/handoff/accepted/README.md).
set(accepted_dir ${CMAKE_CURRENT_SOURCE_DIR}/accepted)
lmhls_add_header_tu_tests(handoff_accept_header ${accepted_dir} ${accepted_dir}/hls)
add_test(NAME handoff_accept_includes
         COMMAND ${py} ${scripts}/check_hls_headers.py --root ${accepted_dir} ${accepted_dir}/hls)
add_test(NAME handoff_accept_loops COMMAND ${py} ${scripts}/check_hls_loops.py ${accepted_dir}/hls)
add_test(NAME handoff_accept_pragmas COMMAND ${py} ${scripts}/check_hls_pragmas.py ${accepted_dir}/hls)
add_test(NAME handoff_accept_instantiate
         COMMAND ${CMAKE_CXX_COMPILER} ${LMHLS_HLS_STRICT_FLAGS} -fsyntax-only -I${accepted_dir}
                 ${accepted_dir}/instantiate.cpp)
set_tests_properties(handoff_accept_includes handoff_accept_loops handoff_accept_pragmas handoff_accept_instantiate
                     PROPERTIES LABELS "handoff" TIMEOUT 120)
