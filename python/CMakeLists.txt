# The Python module lmhls._core (nanobind), built from the same host libraries as the CLI. Configured
# only with -DLMHLS_PYTHON=ON, which `pip install .` sets (pyproject.toml); installed in component
# "python" next to the pure-Python package python/lmhls.
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir OUTPUT_STRIP_TRAILING_WHITESPACE
                OUTPUT_VARIABLE nanobind_ROOT RESULT_VARIABLE nanobind_rc)
if(NOT nanobind_rc EQUAL 0)
  message(FATAL_ERROR "nanobind not found for ${Python_EXECUTABLE}: run scripts/setup.sh (pip installs it)")
endif()
find_package(nanobind CONFIG REQUIRED)

nanobind_add_module(_core NB_STATIC
  src/module.cpp
  src/arrays.cpp
  src/bind_refine.cpp
  src/bind_images.cpp
  src/bind_ba.cpp
)
target_link_libraries(_core PRIVATE lmhls::host lmhls::cli lmhls::version)
install(TARGETS _core LIBRARY DESTINATION lmhls COMPONENT python)
