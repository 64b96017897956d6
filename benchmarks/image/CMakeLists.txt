# The image path against OpenCV's own pipeline on the same pair, in one process, runs alternating.
add_executable(bench_pair_vs_opencv bench_pair_vs_opencv.cpp)
target_link_libraries(bench_pair_vs_opencv PRIVATE lmhls_image)

# Where SIFT's keypoints come from as an image grows (the figures behind the image path's size policy).
add_executable(sift_octave_share sift_octave_share.cpp)
target_link_libraries(sift_octave_share PRIVATE lmhls_image)
