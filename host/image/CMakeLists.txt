# Image-pair front end of `lmhls refine` (issue 4): loading, SIFT + FLANN matching, robust initial F,
# drawing, batch runner, and the scene renderer behind the bundled sample pair.
target_sources(lmhls_host PRIVATE
  batch.cpp
  degeneracy.cpp
  draw.cpp
  features.cpp
  image_command.cpp
  image_io.cpp
  pair_pipeline.cpp
  render_scene.cpp
  robust_init.cpp
)

# Deterministic renderer of the sample pair (scripts/make_sample_pair.sh). Links only what it needs, so it
# does not depend on the RFM core.
add_executable(lmhls_render_pair render_pair_main.cpp render_scene.cpp
  ${PROJECT_SOURCE_DIR}/host/common/atomic_file.cpp ${PROJECT_SOURCE_DIR}/host/common/errors.cpp
  ${PROJECT_SOURCE_DIR}/host/common/terminal_text.cpp)
target_include_directories(lmhls_render_pair PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(lmhls_render_pair PRIVATE Eigen3::Eigen ${OpenCV_LIBS} CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(lmhls_render_pair PRIVATE -Wall -Wextra)

# Accuracy on real pairs vs OpenCV's estimators (scripts/eval_real_pairs.sh; needs ../shared/data).
add_executable(lmhls_eval_pairs eval_pairs_main.cpp)
target_link_libraries(lmhls_eval_pairs PRIVATE lmhls_host)
target_compile_options(lmhls_eval_pairs PRIVATE -Wall -Wextra)
