#!/usr/bin/env bash
# Sets up, builds and runs every test (ctest). This is what CI runs.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/setup.sh"
# ccache lets the Python build below reuse the host objects of this build (issue 13).
if command -v ccache >/dev/null; then export CMAKE_CXX_COMPILER_LAUNCHER="${CMAKE_CXX_COMPILER_LAUNCHER:-ccache}"; fi
"$root/scripts/build.sh"
cd "${LMHLS_BUILD_DIR:-$root/build}"
ctest --output-on-failure -j "$(nproc)" --timeout 900
# Python module (issue 13): pip install . and the pytest suite.
"$root/scripts/test_python.sh"
