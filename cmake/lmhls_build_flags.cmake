# Compile flags of lmhls's own build, in one place and exported to nobody: the installed package's targets
# carry only what a user's compiler needs (the kernels' pragma and label warnings off, C++14 / C++17).
#  - warnings: -Wall -Wextra on every target of this build (tests and tools included);
#  - C-simulation speed (docs/rfm.md): the kernels never read errno nor enable floating-point traps, so
#    sqrt inlines and the branch-free fused pass vectorises; results are unchanged (not -ffast-math). A
#    user's build of the kernels chooses its own flags;
#  - LMHLS_NATIVE: C-simulation for this machine's instruction set;
#  - the linker: LLVM's lld when the compiler can use it (scripts/setup.sh installs it). Linking ~190
#    executables against the static host libraries is a fifth of a cold sanitizer build with ld.bfd;
#    lld links the same objects 4-15x faster (test_image_units 0.96 -> 0.22 s, release, this machine).
#    LMHLS_LINKER=default keeps the compiler's own.
#  - LMHLS_UNITY_BUILD: each target's sources compiled up to 8 files at a time (CMake's unity build), so
#    Eigen, OpenCV, JSON and the kernels' templates are parsed and instantiated once per batch instead of
#    once per file (the test command's timings are in the README). Source files of one target keep their
#    file-local names apart (no two define the same name in an anonymous namespace);
#    LMHLS_UNITY_BUILD=OFF compiles file by file, which also proves that each file includes what it uses.
# Directory scope: they apply to every target below the top-level CMakeLists.txt, and to nothing a
# consumer of the package compiles.
option(LMHLS_NATIVE "C-simulation for this machine's instruction set (-march=native); OFF = portable" OFF)
option(LMHLS_UNITY_BUILD "Compile each target's sources in batches (faster cold builds)" ON)
set(CMAKE_UNITY_BUILD ${LMHLS_UNITY_BUILD})
set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
add_compile_options(-Wall -Wextra -fno-math-errno -fno-trapping-math)
if(LMHLS_NATIVE)
  add_compile_options(-march=native)
endif()
set(LMHLS_LINKER "lld" CACHE STRING "linker for lmhls's own executables: lld (when usable) or default")
if(LMHLS_LINKER STREQUAL "lld")
  include(CheckLinkerFlag)
  check_linker_flag(CXX -fuse-ld=lld LMHLS_HAVE_LLD)
  if(LMHLS_HAVE_LLD)
    add_link_options(-fuse-ld=lld)
  endif()
endif()
# The host libraries link into the Python module (a shared object) as well as into the executables.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
