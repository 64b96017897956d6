# The lmhls command line: run_cli() and one file per subcommand, over every host component.
add_library(lmhls_cli STATIC
  run_cli.cpp
  ${PROJECT_SOURCE_DIR}/host/rfm/refine_command.cpp
  ${PROJECT_SOURCE_DIR}/host/image/image_command.cpp
  ${PROJECT_SOURCE_DIR}/host/ba/ba_command.cpp
  ${PROJECT_SOURCE_DIR}/host/colmap/colmap_command.cpp
  ${PROJECT_SOURCE_DIR}/host/device/device_command.cpp
)
target_link_libraries(lmhls_cli PUBLIC lmhls_host CLI11::CLI11)
lmhls_use_cli11(lmhls_cli)

add_executable(lmhls main.cpp)
target_link_libraries(lmhls PRIVATE lmhls_cli)
set_target_properties(lmhls PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/host)  # build/host/lmhls
lmhls_use_cli11(lmhls)
