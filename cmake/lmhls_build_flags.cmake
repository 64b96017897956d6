# Compile flags of lmhls's own build, in one place and exported to nobody: the installed package's targets
# carry only what a user's compiler needs (the kernels' pragma and label warnings off, C++14 / C++17).
#  - warnings: -Wall -Wextra on every target of this build (tests and tools included);
#  - C-simulation speed (docs/rfm.md): the kernels never read errno nor enable floating-point traps, so
#    sqrt inlines and the branch-free fused pass vectorises; results are unchanged (not -ffast-math). A
#    user's build of the kernels chooses its own flags;
#  - LMHLS_NATIVE: C-simulation for this machine's instruction set.
# Directory scope: they apply to every target below the top-level CMakeLists.txt, and to nothing a
# consumer of the package compiles.
option(LMHLS_NATIVE "C-simulation for this machine's instruction set (-march=native); OFF = portable" OFF)
add_compile_options(-Wall -Wextra -fno-math-errno -fno-trapping-math)
if(LMHLS_NATIVE)
  add_compile_options(-march=native)
endif()
# The host libraries link into the Python module (a shared object) as well as into the executables.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
