# libFuzzer harnesses. Each harness/<name>.cpp defines LLVMFuzzerTestOneInput for one reader or
# kernel. Two ways to build them:
#  - always: fuzz_replay_<name>, the harness linked with replay_main.cpp, run by ctest on the seed corpus
#    (corpus/<name>/) and on every saved regression input (regressions/<name>/), with any compiler, so a
#    crash once found stays fixed in the normal suite;
#  - with -DLMHLS_FUZZ=ON (clang; lmhls_host is then built with -fsanitize=fuzzer-no-link and, with
#    LMHLS_SANITIZE, everything with ASan + UBSan): fuzz_<name>, a libFuzzer binary, and a short run of it per harness as a
#    ctest case labelled `fuzz` (LMHLS_FUZZ_SECONDS each, default 15). scripts/fuzz.sh runs longer ones.
set(lmhls_fuzz_harnesses match_file bal pairs_list image_header rfm_kernel ba_kernel colmap_model colmap_database)
set(LMHLS_FUZZ_SECONDS 15 CACHE STRING "Seconds per harness of the ctest `fuzz` runs")

foreach(name ${lmhls_fuzz_harnesses})
  # The harness is compiled once, with the host's coverage flags (LMHLS_HOST_COMPILE_OPTIONS: libFuzzer's
  # -fsanitize=fuzzer-no-link in a fuzz build), and linked into both programs.
  add_library(fuzz_harness_${name} OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/harness/fuzz_${name}.cpp)
  target_compile_options(fuzz_harness_${name} PRIVATE ${LMHLS_HOST_COMPILE_OPTIONS})
  target_link_libraries(fuzz_harness_${name} PRIVATE lmhls_host)
  add_executable(fuzz_replay_${name} harness/replay_main.cpp)
  target_link_libraries(fuzz_replay_${name} PRIVATE fuzz_harness_${name} lmhls_host)
  add_test(NAME fuzz_replay.${name}
           COMMAND fuzz_replay_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
                   ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  set_tests_properties(fuzz_replay.${name} PROPERTIES LABELS "fuzz_replay" TIMEOUT 300)

  if(LMHLS_FUZZ)
    add_executable(fuzz_${name} $<TARGET_OBJECTS:fuzz_harness_${name}>)
    target_link_libraries(fuzz_${name} PRIVATE lmhls_host)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    set(work ${CMAKE_CURRENT_BINARY_DIR}/ctest_work/${name})  # apart from scripts/fuzz.sh runs (work/)
    # New inputs go to the build tree's corpus (first directory); the repository's seeds are read only.
    add_test(NAME fuzz.${name}
             COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1 LMHLS_FUZZ_SEED=1
                     ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh --one ${name} $<TARGET_FILE:fuzz_${name}>
                     ${LMHLS_FUZZ_SECONDS} ${work})
    set_tests_properties(fuzz.${name} PROPERTIES LABELS "fuzz" TIMEOUT 600)
  endif()
endforeach()
