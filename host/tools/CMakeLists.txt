# Synthetic match files (scripts/make_sample_matches.sh, the refine CLI tests).
lmhls_add_tool(lmhls_gen_matches gen_matches.cpp)
target_link_libraries(lmhls_gen_matches PRIVATE lmhls_rfm)
# Next to the CLI (build/host/), where the scripts and tests look for it.
set_target_properties(lmhls_gen_matches PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/host)
