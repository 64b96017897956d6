# Image pairs: loading, SIFT + FLANN matching, robust initial F, planar / rotation tests, drawing, batches,
# and the scene renderer behind the bundled sample pair.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs features2d flann calib3d)
add_library(lmhls_image STATIC
  batch.cpp
  degeneracy.cpp
  draw.cpp
  features.cpp
  prefaulted_allocator.cpp
  image_io.cpp
  pair_pipeline.cpp
  pair_truth.cpp
  strecha_camera.cpp
  render_scene.cpp
  robust_init.cpp
)
target_link_libraries(lmhls_image PUBLIC lmhls_rfm ${OpenCV_LIBS} Threads::Threads)

# Deterministic renderer of the sample pair (scripts/make_sample_pair.sh).
lmhls_add_tool(lmhls_render_pair render_pair_main.cpp)
target_link_libraries(lmhls_render_pair PRIVATE lmhls_image)

# Accuracy on real pairs vs OpenCV's estimators (scripts/eval_real_pairs.sh; needs ../shared/data).
lmhls_add_tool(lmhls_eval_pairs eval_pairs_main.cpp)
target_link_libraries(lmhls_eval_pairs PRIVATE lmhls_image)
