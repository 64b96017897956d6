# COLMAP integration (issue 14): the database reader/writer and `lmhls colmap verify`, COLMAP models in and
# out of `lmhls ba --colmap-model`, pose evaluation against known cameras, and the N-view renderer.
find_package(SQLite3 REQUIRED)
target_sources(lmhls_host PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/colmap_ba.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/colmap_command.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/colmap_database.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/colmap_model.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/pose_evaluation.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/render_views.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/two_view_verification.cpp
)
target_link_libraries(lmhls_host PUBLIC SQLite::SQLite3)

add_executable(lmhls_render_views ${CMAKE_CURRENT_SOURCE_DIR}/render_views_main.cpp)
target_link_libraries(lmhls_render_views PRIVATE lmhls_host)
target_compile_options(lmhls_render_views PRIVATE -Wall -Wextra)
