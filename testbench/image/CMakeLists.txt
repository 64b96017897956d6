# Image path of `lmhls refine`: end to end on rendered pairs, every bad-input class, batch mode.
# They run the built CLI, so they depend on it. `slow`: each case takes seconds (SIFT on rendered pairs).
lmhls_add_test(test_image_refine image_refine_test.cpp LABELS slow)
add_dependencies(test_image_refine lmhls)
lmhls_add_test(test_image_bad_input image_bad_input_test.cpp)
add_dependencies(test_image_bad_input lmhls)
lmhls_add_test(test_image_batch image_batch_test.cpp LABELS slow)
add_dependencies(test_image_batch lmhls)
lmhls_add_test(test_image_units image_units_test.cpp)
# Kinds of scene (planar with and without parallax, rotation, few matches, wide baseline, repeated texture).
lmhls_add_test(test_image_scenes image_scenes_test.cpp LABELS slow)
add_dependencies(test_image_scenes lmhls)
