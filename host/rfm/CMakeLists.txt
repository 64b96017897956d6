add_library(lmhls_rfm STATIC
  eight_point.cpp
  hartley_normalization.cpp
  match_io.cpp
  refine.cpp
  refine_report.cpp
  refine_settings.cpp
  synthetic_two_view.cpp
)
target_link_libraries(lmhls_rfm PUBLIC lmhls_common lmhls_device lmhls_hls Eigen3::Eigen nlohmann_json::nlohmann_json)
