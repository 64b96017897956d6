#!/usr/bin/env bash
# Configures and builds lmhls with a preset of CMakePresets.json: `release` (default, in build/) or
# `sanitize` (LMHLS_PRESET=sanitize, in build-asan/). LMHLS_BUILD_DIR puts the build elsewhere; extra
# arguments go to cmake (e.g. -DLMHLS_NATIVE=ON); a target list after `--target` limits what is built.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
preset="${LMHLS_PRESET:-release}"
configure=() targets=()
while [ $# -gt 0 ]; do
  if [ "$1" = "--target" ]; then shift; targets=("$@"); break; fi
  configure+=("$1"); shift
done
dir=()
[ -n "${LMHLS_BUILD_DIR:-}" ] && dir=(-B "$LMHLS_BUILD_DIR")
(cd "$root" && cmake --preset "$preset" "${dir[@]}" "${configure[@]}" >/dev/null)
build="${LMHLS_BUILD_DIR:-$root/$( [ "$preset" = sanitize ] && echo build-asan || echo build )}"
if [ "${#targets[@]}" -gt 0 ]; then
  cmake --build "$build" -j "$(nproc)" --target "${targets[@]}"
else
  cmake --build "$build" -j "$(nproc)"
fi
