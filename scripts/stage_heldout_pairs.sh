#!/usr/bin/env bash
# Builds a data folder for scripts/eval_pairs.sh with a held-out set beside the development pairs: the
# annotated pairs of danini/magsac's data/fundamental_matrix (Kusvod2 and the other single-scene pairs) that
# ../shared/data does not hold. The defaults were chosen on pairs-dev/ only, so these measure what a user
# with other photos gets.
#   scripts/stage_heldout_pairs.sh MAGSAC_DIR OUT_DIR
#   LMHLS_DATA_DIR=OUT_DIR scripts/eval_pairs.sh
# MAGSAC_DIR: a clone of https://github.com/danini/magsac (or its data/fundamental_matrix folder). OUT_DIR
# gets links, not copies: pairs-dev and pairs point at the shared data, pairs-heldout/<name>/ at the clone.
# Kept: pairs whose rows are labelled 0/1 only (one rigid scene; AdelaideRMF's multi-structure pairs,
# labels 2 and up, have no single true F) and whose two images are present.
set -euo pipefail
if [ $# -ne 2 ]; then
  echo "usage: scripts/stage_heldout_pairs.sh MAGSAC_DIR OUT_DIR" >&2
  exit 2
fi
root="$(cd "$(dirname "$0")/.." && pwd)"
shared="${LMHLS_SHARED_DATA:-$root/../shared/data}"
src="$1"
[ -d "$src/data/fundamental_matrix" ] && src="$src/data/fundamental_matrix"
if ! ls "$src"/*_pts.txt >/dev/null 2>&1; then
  echo "stage_heldout_pairs: no *_pts.txt in $src (expected a clone of danini/magsac)" >&2
  exit 3
fi
if [ ! -d "$shared/pairs-dev" ]; then
  echo "stage_heldout_pairs: $shared/pairs-dev not found (the development pairs and OpenCV's figures)" >&2
  exit 3
fi
src="$(cd "$src" && pwd)"
out="$2"
mkdir -p "$out/pairs-heldout"
ln -sfn "$(cd "$shared/pairs-dev" && pwd)" "$out/pairs-dev"
[ -d "$shared/pairs" ] && ln -sfn "$(cd "$shared/pairs" && pwd)" "$out/pairs"
kept=0
for pts in "$src"/*_pts.txt; do
  name="$(basename "$pts" _pts.txt)"
  # Already in the shared data (development or held-out pairs there): not twice.
  if [ -e "$shared/pairs-dev/$name" ] || [ -e "$shared/pairs/kusvod2-$name" ] || [ -e "$shared/pairs/$name" ]; then
    continue
  fi
  if awk '$NF != 0 && $NF != 1 { bad = 1 } END { exit !bad }' "$pts"; then continue; fi
  a="" b=""
  for ext in png jpg; do
    [ -f "$src/${name}A.$ext" ] && a="$src/${name}A.$ext"
    [ -f "$src/${name}B.$ext" ] && b="$src/${name}B.$ext"
  done
  if [ -z "$a" ] || [ -z "$b" ]; then
    echo "stage_heldout_pairs: $name: images absent, left out" >&2
    continue
  fi
  mkdir -p "$out/pairs-heldout/$name"
  ln -sfn "$a" "$out/pairs-heldout/$name/$(basename "$a")"
  ln -sfn "$b" "$out/pairs-heldout/$name/$(basename "$b")"
  ln -sfn "$pts" "$out/pairs-heldout/$name/${name}_pts.txt"
  kept=$((kept + 1))
done
echo "stage_heldout_pairs: $kept held-out pairs in $out/pairs-heldout" >&2
