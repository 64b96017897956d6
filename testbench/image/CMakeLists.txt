# Image path of `lmhls refine`: end to end on rendered pairs, every bad-input class, batch mode.
# They run the built CLI, so they depend on it. `slow`: each case takes seconds (SIFT on rendered pairs).
lmhls_add_test(test_image_refine test_image_refine.cpp LABELS slow)
add_dependencies(test_image_refine lmhls)
lmhls_add_test(test_image_bad_input test_image_bad_input.cpp)
add_dependencies(test_image_bad_input lmhls)
lmhls_add_test(test_image_batch test_image_batch.cpp LABELS slow)
add_dependencies(test_image_batch lmhls)
lmhls_add_test(test_image_units test_image_units.cpp)
# Kinds of scene (planar with and without parallax, rotation, few matches, wide baseline, repeated texture).
lmhls_add_test(test_image_scenes test_image_scenes.cpp LABELS slow)
add_dependencies(test_image_scenes lmhls)
