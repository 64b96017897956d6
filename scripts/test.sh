#!/usr/bin/env bash
# Sets up, builds and runs every test (ctest). This is what CI runs.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/setup.sh"
# ccache lets the Python build below reuse the host objects of this build.
if command -v ccache >/dev/null; then export CMAKE_CXX_COMPILER_LAUNCHER="${CMAKE_CXX_COMPILER_LAUNCHER:-ccache}"; fi
"$root/scripts/build.sh"
cd "${LMHLS_BUILD_DIR:-$root/build}"
ctest --output-on-failure -j "$(nproc)" --timeout 900
# Python module: pip install . and the pytest suite.
"$root/scripts/test_python.sh"
# The whole suite again under AddressSanitizer + UndefinedBehaviorSanitizer (clang, build-asan/), with the
# libFuzzer harnesses and a short run of each (ctest label `fuzz`). LMHLS_SANITIZERS=0 skips it.
if [ "${LMHLS_SANITIZERS:-1}" = "1" ]; then
  LMHLS_BUILD_DIR="${LMHLS_ASAN_BUILD_DIR:-$root/build-asan}" "$root/scripts/build.sh" \
    -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1" \
    -DLMHLS_SANITIZE=ON -DLMHLS_FUZZ=ON
  cd "${LMHLS_ASAN_BUILD_DIR:-$root/build-asan}"
  # Not the hand-off label: its checks are strict compiles with gcc-only flags (-fcallgraph-info), and its
  # testbenches already run under ASan + UBSan in the normal build (handoff_sanitize_*).
  ctest --output-on-failure -j "$(nproc)" --timeout 900 -LE handoff
fi
