# Driver of the install_consumer_project test (cmake -P). Every step must succeed; the consumer's programs
# check their own results and exit non-zero otherwise.
cmake_minimum_required(VERSION 3.20)
set(prefix ${LMHLS_WORK_DIR}/prefix)
set(build ${LMHLS_WORK_DIR}/build)
file(REMOVE_RECURSE ${LMHLS_WORK_DIR})

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "${what}:\n${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (exit ${rc})")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

run("install" ${CMAKE_COMMAND} --install ${LMHLS_BUILD_DIR} --prefix ${prefix})
# The package names its dependencies by target: no library path of this machine is baked into it.
file(GLOB exports ${prefix}/lib/cmake/lmhls/*.cmake)
foreach(f IN LISTS exports)
  file(READ ${f} text)
  if(text MATCHES "/usr/[^;\" ]*\\.(so|a)")
    message(FATAL_ERROR "${f} names a library by path (${CMAKE_MATCH_0}): the package is not relocatable")
  endif()
endforeach()
# Nothing of the source or build tree may be needed by the consumer: it sees only the prefix (plus the
# system packages the config file looks up).
set(launcher "")
if(LMHLS_CXX_COMPILER_LAUNCHER)
  set(launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${LMHLS_CXX_COMPILER_LAUNCHER})
endif()
set(flags "")
if(LMHLS_CONSUMER_FLAGS)
  set(flags "-DCMAKE_CXX_FLAGS=${LMHLS_CONSUMER_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${LMHLS_CONSUMER_FLAGS}")
endif()
run("configure consumer" ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_LIST_DIR}/consumer -B ${build} -G ${LMHLS_GENERATOR}
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_CXX_COMPILER=${LMHLS_CXX_COMPILER} ${launcher}
    -DLMHLS_EXPECTED_VERSION=${LMHLS_VERSION} ${flags})
run("build consumer" ${CMAKE_COMMAND} --build ${build} -j 2)
run("kernel consumer" ${build}/kernel_consumer)
foreach(consumer host_consumer all_consumer)
  run("${consumer}" ${build}/${consumer} ${LMHLS_SOURCE_DIR}/data/sample_matches/matches_96.txt)
  if(NOT last_output MATCHES "lmhls ${LMHLS_VERSION}")
    message(FATAL_ERROR "${consumer} did not report version ${LMHLS_VERSION}")
  endif()
endforeach()
file(REMOVE_RECURSE ${LMHLS_WORK_DIR})
