# The image path against OpenCV's own pipeline on the same pair, in one process, runs alternating.
add_executable(bench_pair_vs_opencv bench_pair_vs_opencv.cpp)
target_link_libraries(bench_pair_vs_opencv PRIVATE lmhls_image)
