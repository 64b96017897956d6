# Synthetic match files (scripts/make_sample_matches.sh, the refine CLI tests).
lmhls_add_tool(lmhls_gen_matches gen_matches.cpp)
target_link_libraries(lmhls_gen_matches PRIVATE lmhls_rfm)
