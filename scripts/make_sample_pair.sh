#!/usr/bin/env bash
# Regenerates the bundled sample pair data/sample_pair/ (deterministic, no network): two 640x480 views of a
# textured box, panels and ground plane rendered from known cameras, with the true F, the cameras and a set
# of exact correspondences. Builds the renderer (target lmhls_render_pair) in $LMHLS_BUILD_DIR (default build/).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${LMHLS_BUILD_DIR:-$root/build}"
[ -f "$build/build.ninja" ] || [ -f "$build/Makefile" ] || cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" --target lmhls_render_pair -j "$(nproc)" >/dev/null
out="$root/data/sample_pair"
mkdir -p "$out"
"$build/host/image/lmhls_render_pair" "$out" --baseline 0.5 --yaw -4 --pitch 1 --roll 2 --seed 1 "$@"
echo "wrote $out: $(ls "$out" | tr '\n' ' ')"
