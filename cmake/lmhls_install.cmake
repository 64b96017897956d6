# Installation and packaging of lmhls, included from the top-level CMakeLists.txt after host/:
#  - the version header generated from project(VERSION) (lmhls --version, the CMake package, lmhls.__version__);
#  - `cmake --install build --prefix P`: headers, the component libraries, the CLI, lmhlsConfig.cmake with
#    one export file per component, so find_package(lmhls COMPONENTS rfm) looks up only rfm's dependencies:
#      lmhls::kernels  hls/ templates (INTERFACE, C++14, no dependency)
#      lmhls::common   messages, exit codes, input files
#      lmhls::device   the shipped tops from the host: C-simulation, XRT (XRT when built with it)
#      lmhls::rfm      RFM kernel wrapper                    (Eigen, nlohmann_json)
#      lmhls::image    image pairs to a refined F            (OpenCV)
#      lmhls::ba       bundle adjustment                     (CHOLMOD)
#      lmhls::colmap   COLMAP databases and models           (SQLite)
#      lmhls::host     all of the above
#  - with -DLMHLS_PYTHON=ON (set by pyproject.toml), the Python module in python/.
option(LMHLS_PYTHON "Build the Python module (python/; pip install . sets this)" OFF)
if(LMHLS_PREBUILT_HOST)  # the host libraries, version header and package are the prebuilt tree's
  add_subdirectory(${PROJECT_SOURCE_DIR}/python ${PROJECT_BINARY_DIR}/python)
  return()
endif()
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(LMHLS_GENERATED_DIR ${PROJECT_BINARY_DIR}/generated)
configure_file(${PROJECT_SOURCE_DIR}/cmake/lmhls_version.hpp.in ${LMHLS_GENERATED_DIR}/lmhls/version.hpp @ONLY)
# Only the targets that print the version see the generated folder, so the host libraries compile with the
# same command line in every build tree (the Python build then gets their objects from ccache when present).
add_library(lmhls_version INTERFACE)
target_include_directories(lmhls_version INTERFACE $<BUILD_INTERFACE:${LMHLS_GENERATED_DIR}>
                                                   $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(lmhls_cli PRIVATE lmhls_version)

# The build tree's include paths point into the source tree; the installed ones into <prefix>/include.
# Only the source-tree entry is rewritten (other entries stay as they are).
function(lmhls_installable_includes target)
  get_target_property(dirs ${target} INTERFACE_INCLUDE_DIRECTORIES)
  set(out "")
  foreach(dir IN LISTS dirs)
    if(dir STREQUAL PROJECT_SOURCE_DIR)
      list(APPEND out "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>" "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
    else()
      list(APPEND out "${dir}")
    endif()
  endforeach()
  set_property(TARGET ${target} PROPERTY INTERFACE_INCLUDE_DIRECTORIES "${out}")
endfunction()
lmhls_installable_includes(lmhls_hls)
lmhls_installable_includes(lmhls_common)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/hls/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hls
        FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/host/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/host
        FILES_MATCHING PATTERN "*.hpp" PATTERN "cli" EXCLUDE)
install(FILES ${LMHLS_GENERATED_DIR}/lmhls/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/lmhls)
set(LMHLS_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/lmhls)
# component : target. One export set each; lmhlsConfig.cmake includes those a find_package asks for,
# with their dependencies (the order below is the dependency order).
set(LMHLS_COMPONENTS kernels:lmhls_hls common:lmhls_common device:lmhls_device rfm:lmhls_rfm image:lmhls_image ba:lmhls_ba
                     colmap:lmhls_colmap host:lmhls_host)
foreach(pair IN LISTS LMHLS_COMPONENTS)
  string(REPLACE ":" ";" pair "${pair}")
  list(GET pair 0 component)
  list(GET pair 1 target)
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${component})
  add_library(lmhls::${component} ALIAS ${target})  # the same name inside this build as in the package
  install(TARGETS ${target} EXPORT lmhls_${component}_targets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT lmhls_${component}_targets NAMESPACE lmhls:: DESTINATION ${LMHLS_CMAKE_DIR}
          FILE lmhls_${component}_targets.cmake)
endforeach()
install(TARGETS lmhls RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

string(REPLACE ";" " " LMHLS_OPENCV_COMPONENTS "core;imgproc;imgcodecs;features2d;flann;calib3d")
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/lmhlsConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/lmhlsConfig.cmake
                              INSTALL_DESTINATION ${LMHLS_CMAKE_DIR}
                              PATH_VARS CMAKE_INSTALL_INCLUDEDIR CMAKE_INSTALL_BINDIR)
# 0.x: a minor release may change the API, so only the same major.minor is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/lmhlsConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/lmhlsConfig.cmake ${PROJECT_BINARY_DIR}/lmhlsConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/FindCHOLMOD.cmake ${PROJECT_SOURCE_DIR}/cmake/FindXRT.cmake
        DESTINATION ${LMHLS_CMAKE_DIR})

# The host libraries of this tree as imported targets, for a Python build that links them
# (-DLMHLS_PREBUILT_HOST=<this tree>, scripts/test_python.sh).
set_target_properties(lmhls_cli PROPERTIES EXPORT_NAME cli)
set_target_properties(lmhls_version PROPERTIES EXPORT_NAME version)
add_library(lmhls::cli ALIAS lmhls_cli)
add_library(lmhls::version ALIAS lmhls_version)
export(TARGETS lmhls_hls lmhls_common lmhls_device lmhls_rfm lmhls_image lmhls_ba lmhls_colmap lmhls_host lmhls_cli lmhls_version
       NAMESPACE lmhls:: FILE ${PROJECT_BINARY_DIR}/lmhls_prebuilt_host.cmake)

if(LMHLS_PYTHON)
  add_subdirectory(${PROJECT_SOURCE_DIR}/python ${PROJECT_BINARY_DIR}/python)
endif()
