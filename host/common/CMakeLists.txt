add_library(lmhls_common STATIC
  atomic_file.cpp
  errors.cpp
  input_file.cpp
  number_text.cpp
  terminal_text.cpp
  worker_pool.cpp
)
target_include_directories(lmhls_common PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(lmhls_common PUBLIC cxx_std_17)
target_link_libraries(lmhls_common PUBLIC Threads::Threads)  # worker_pool
