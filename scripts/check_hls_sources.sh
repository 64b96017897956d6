#!/usr/bin/env bash
# Quick pre-commit check of hls/ without a build: includes and forbidden constructs, loop labels and
# trip counts, pragma names and options (the same checkers ctest runs as handoff_hls_*). For the strict
# per-header compiles, the call-graph/stack check of each top and the C-sim testbenches, run
#   ctest -L handoff        (docs/vitis_handoff.md)
# Usage: scripts/check_hls_sources.sh [PATH...]     (default: hls/). Exit 0 only if all three pass.
set -uo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
py=/usr/bin/python3; [ -x "$py" ] || py=python3
paths=("$@"); [ ${#paths[@]} -eq 0 ] && paths=("$root/hls")
rc=0
"$py" "$root/scripts/check_hls_headers.py" --root "$root" "${paths[@]}" || rc=1
"$py" "$root/scripts/check_hls_loops.py" "${paths[@]}" || rc=1
"$py" "$root/scripts/check_hls_pragmas.py" "${paths[@]}" || rc=1
exit $rc
