#!/usr/bin/env bash
# One row per pipeline choice of `lmhls refine IMG1 IMG2`: the error (px) on every annotated pair and the
# summary ratios of scripts/eval_pairs.sh, each choice changed alone from the defaults (docs/refine_images.md,
# "What each choice bought"). Data: ../shared/data or $LMHLS_DATA_DIR; skipped when absent.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
data="${LMHLS_DATA_DIR:-$root/../shared/data}"
if [ ! -d "$data" ]; then
  echo "eval_pairs_ablation: $data not found (real pairs are not part of the repository): skipping"
  exit 0
fi
choices=(
  ""
  "--no-rootsift"
  "--residual symmetric --inlier-threshold 3 --loss-scale 1"
  "--no-rootsift --residual symmetric --inlier-threshold 3 --loss-scale 1"
  "--refine-on all"
  "--loss none"
  "--rounds 1"
  "--plane-parallax"
  "--init-method best"
  "--mutual"
  "--ratio 0.7"
  "--ratio 0.9"
)
for c in "${choices[@]}"; do
  # shellcheck disable=SC2086
  out="$("$root/scripts/eval_pairs.sh" "$@" -- $c)"
  echo "### ${c:-(defaults)}"
  echo "$out" | awk '$1=="pair"{go=1; next} go && NF>10 && $6 ~ /^[0-9.]+$/ {printf "%s %s%s  ", $1, $6, ($5=="-"?"":"(" $5 ")")} END{print ""}'
  echo "$out" | grep -E "^vs |^reported degenerate" || true
done
