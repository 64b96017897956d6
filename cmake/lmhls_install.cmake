# Installation and packaging of lmhls, included from the top-level CMakeLists.txt after host/:
#  - the version header generated from project(VERSION) (lmhls --version, the CMake package, lmhls.__version__);
#  - position-independent host code, so the one static library also links into the Python module;
#  - `cmake --install build --prefix P`: headers, liblmhls_host.a, the CLI, lmhlsConfig.cmake + version file
#    exporting lmhls::kernels (INTERFACE, hls/) and lmhls::host;
#  - with -DLMHLS_PYTHON=ON (set by pyproject.toml), the Python module in python/.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(LMHLS_GENERATED_DIR ${PROJECT_BINARY_DIR}/generated)
configure_file(${PROJECT_SOURCE_DIR}/cmake/lmhls_version.hpp.in ${LMHLS_GENERATED_DIR}/lmhls/version.hpp @ONLY)
# Only the targets that print the version see the generated folder, so lmhls_host compiles with the same
# command line in every build tree (the Python build then gets the host objects from ccache when present).
add_library(lmhls_version INTERFACE)
target_include_directories(lmhls_version INTERFACE $<BUILD_INTERFACE:${LMHLS_GENERATED_DIR}>
                                                   $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(lmhls_cli PRIVATE lmhls_version)

set_target_properties(lmhls_host PROPERTIES POSITION_INDEPENDENT_CODE ON)
# host/ needs C++17 from its users; hls/ stays C++14 (what Vitis HLS documents).
target_compile_features(lmhls_host INTERFACE cxx_std_17)

# The build tree's include paths point into the source tree; the installed ones into <prefix>/include.
# Only the source-tree entry is rewritten (other areas' entries stay as they are). hls/'s -Wall -Wextra are
# the project's own warnings and stay in the build tree; the pragma / label suppressions travel with the
# kernels (vendor pragmas are unknown to host compilers).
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
lmhls_installable_includes(lmhls_host)
get_target_property(hls_options lmhls_hls INTERFACE_COMPILE_OPTIONS)
list(TRANSFORM hls_options REPLACE "^(-Wall|-Wextra)$" "$<BUILD_INTERFACE:\\1>")
set_property(TARGET lmhls_hls PROPERTY INTERFACE_COMPILE_OPTIONS "${hls_options}")
set_target_properties(lmhls_hls PROPERTIES EXPORT_NAME kernels)
set_target_properties(lmhls_host PROPERTIES EXPORT_NAME host)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/hls/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hls
        FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/host/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/host
        FILES_MATCHING PATTERN "*.hpp" PATTERN "cli" EXCLUDE)
install(FILES ${LMHLS_GENERATED_DIR}/lmhls/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/lmhls)
install(TARGETS lmhls_hls lmhls_host EXPORT lmhlsTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS lmhls RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

set(LMHLS_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/lmhls)
string(REPLACE ";" " " LMHLS_OPENCV_COMPONENTS "core;imgproc;imgcodecs;features2d;flann;calib3d")
install(EXPORT lmhlsTargets NAMESPACE lmhls:: DESTINATION ${LMHLS_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/lmhlsConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/lmhlsConfig.cmake
                              INSTALL_DESTINATION ${LMHLS_CMAKE_DIR}
                              PATH_VARS CMAKE_INSTALL_INCLUDEDIR CMAKE_INSTALL_BINDIR)
# 0.x: a minor release may change the API, so only the same major.minor is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/lmhlsConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/lmhlsConfig.cmake ${PROJECT_BINARY_DIR}/lmhlsConfigVersion.cmake
        DESTINATION ${LMHLS_CMAKE_DIR})

option(LMHLS_PYTHON "Build the Python module (python/; pip install . sets this)" OFF)
if(LMHLS_PYTHON)
  add_subdirectory(${PROJECT_SOURCE_DIR}/python ${PROJECT_BINARY_DIR}/python)
endif()
