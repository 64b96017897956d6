# A ctest fixture that proves a group of tests leaves nothing in $TMPDIR: the setup test makes FOLDER empty,
# the tests run with TMPDIR=FOLDER, and the cleanup test fails listing whatever is left, then removes it.
#   cmake -DFOLDER=<dir> -DSTEP=setup|check -P tmpdir_fixture.cmake
if(STEP STREQUAL "setup")
  file(REMOVE_RECURSE "${FOLDER}")
  file(MAKE_DIRECTORY "${FOLDER}")
elseif(STEP STREQUAL "check")
  file(GLOB left RELATIVE "${FOLDER}" "${FOLDER}/*" "${FOLDER}/.*")
  file(REMOVE_RECURSE "${FOLDER}")
  if(left)
    list(JOIN left ", " left)
    message(FATAL_ERROR "left in TMPDIR by the tests: ${left}")
  endif()
else()
  message(FATAL_ERROR "tmpdir_fixture.cmake: STEP must be setup or check")
endif()
