# COLMAP: the database reader/writer behind `lmhls colmap verify`, models in and out of
# `lmhls ba --colmap-model`, pose evaluation against known cameras, and the N-view renderer.
find_package(SQLite3 REQUIRED)
add_library(lmhls_colmap STATIC
  colmap_ba.cpp
  colmap_database.cpp
  colmap_model.cpp
  pose_evaluation.cpp
  render_views.cpp
  two_view_verification.cpp
)
target_link_libraries(lmhls_colmap PUBLIC lmhls_ba lmhls_image PRIVATE SQLite::SQLite3)

lmhls_add_tool(lmhls_render_views render_views_main.cpp)
target_link_libraries(lmhls_render_views PRIVATE lmhls_colmap)
