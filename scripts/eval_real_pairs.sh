#!/usr/bin/env bash
# Former name of scripts/eval_pairs.sh (which now covers every annotated pair of ../shared/data/pairs*).
exec "$(dirname "$0")/eval_pairs.sh" "$@"
