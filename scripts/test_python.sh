#!/usr/bin/env bash
# `pip install .` and the Python tests (python/tests), against the CLI of the C++ build in build/ (called by
# scripts/test.sh after ctest; skip with LMHLS_WITH_PYTHON=0).
#
# The module is built without isolation (setup_python.sh installed the build requirements) in a
# persistent folder beside the C++ build, with the same compiler, and links that build's host libraries
# (LMHLS_PREBUILT_HOST): only the bindings and nanobind are compiled. A user's `pip install .` compiles
# everything itself.
set -euo pipefail
[ "${LMHLS_WITH_PYTHON:-1}" = "1" ] || exit 0
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${LMHLS_BUILD_DIR:-$root/build}"
cxx=$(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$build/CMakeCache.txt" 2>/dev/null || true)
flags=(-q --disable-pip-version-check --root-user-action=ignore --no-build-isolation -C "build-dir=$build-python"
       -C "cmake.define.LMHLS_PREBUILT_HOST=$build")
if [ -n "$cxx" ]; then
  flags+=(-C "cmake.define.CMAKE_CXX_COMPILER=$cxx")
  # A folder configured with another compiler would have CMake drop its cache half-way: start it afresh.
  old=$(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$build-python/CMakeCache.txt" 2>/dev/null || true)
  if [ -n "$old" ] && [ "$old" != "$cxx" ]; then rm -rf "$build-python"; fi
fi
if python3 -c 'import os, sys, sysconfig; sys.exit(not os.path.exists(os.path.join(sysconfig.get_path("stdlib"), "EXTERNALLY-MANAGED")))'; then
  flags+=(--break-system-packages)
fi
start=$(date +%s)
python3 -m pip install "${flags[@]}" "$root"
echo "test_python: pip install . took $(( $(date +%s) - start )) s" >&2
cd "$root/python/tests"
LMHLS_CLI="$build/host/lmhls" python3 -m pytest -q -p no:cacheprovider .
