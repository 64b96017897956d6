# Synthetic match files (scripts/make_sample_matches.sh, the refine CLI tests).
add_executable(lmhls_gen_matches gen_matches.cpp)
target_link_libraries(lmhls_gen_matches PRIVATE lmhls_rfm)
lmhls_use_cli11(lmhls_gen_matches)
