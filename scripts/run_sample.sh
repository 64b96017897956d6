#!/usr/bin/env bash
# The main job on the bundled default: sets up what is missing, builds, and refines F on the bundled
# rendered image pair (data/sample_pair), writing the picture to build/sample_epipolar.png.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/setup.sh"
"$root/scripts/build.sh" --target lmhls   # only the CLI: the tests and benchmarks are test.sh's
build="${LMHLS_BUILD_DIR:-$root/build}"
"$build/host/lmhls" refine "$root/data/sample_pair/left.png" "$root/data/sample_pair/right.png" \
  --draw "$build/sample_epipolar.png" "$@"
echo "picture: $build/sample_epipolar.png"
