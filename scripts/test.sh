#!/usr/bin/env bash
# Sets up, builds and runs every test: the release build's ctest, the Python module's pytest, then the whole
# suite again under AddressSanitizer + UndefinedBehaviorSanitizer with a short run of each libFuzzer harness
# (LMHLS_SANITIZERS=0 skips that part). This is what CI runs. Presets: CMakePresets.json.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/setup.sh"
"$root/scripts/build.sh"
(cd "$root" && ctest --preset release -j "$(nproc)" ${LMHLS_BUILD_DIR:+--test-dir "$LMHLS_BUILD_DIR"})
"$root/scripts/test_python.sh"
if [ "${LMHLS_SANITIZERS:-1}" = "1" ]; then
  LMHLS_PRESET=sanitize LMHLS_BUILD_DIR="${LMHLS_ASAN_BUILD_DIR:-}" "$root/scripts/build.sh"
  # Not the hand-off label (the preset excludes it): its checks are strict compiles with gcc-only flags
  # (-fcallgraph-info), and its testbenches already run under ASan + UBSan in the release build
  # (handoff_sanitize_*).
  (cd "$root" && ctest --preset sanitize -j "$(nproc)" ${LMHLS_ASAN_BUILD_DIR:+--test-dir "$LMHLS_ASAN_BUILD_DIR"})
fi
