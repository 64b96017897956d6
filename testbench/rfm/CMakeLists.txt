lmhls_add_test(test_rfm residual_test.cpp stream_jacobian_test.cpp lm_end_to_end_test.cpp kernel_status_test.cpp
               lm_stage_test.cpp stream_model_pin_test.cpp
               robust_loss_test.cpp)
lmhls_add_test(test_refine_cli refine_cli_test.cpp)
add_dependencies(test_refine_cli lmhls lmhls_gen_matches)
