target_sources(lmhls_host PRIVATE
  eight_point.cpp
  hartley_normalization.cpp
  match_io.cpp
  refine.cpp
  refine_command.cpp
  refine_report.cpp
  refine_settings.cpp
  synthetic_two_view.cpp
)
