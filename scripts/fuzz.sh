#!/usr/bin/env bash
# Runs every libFuzzer harness of fuzz/ and prints one table row per harness.
#
#   scripts/fuzz.sh [SECONDS]          each harness for SECONDS (default 60)
#   scripts/fuzz.sh --runs N           each harness until N executions (e.g. 1000000 for the long run)
#   scripts/fuzz.sh --one NAME BINARY SECONDS WORKDIR    one harness (what the ctest `fuzz` cases call);
#                                                        SECONDS may be runs:N (until N executions)
#
# The harnesses are built in build-asan/ (clang, ASan + UBSan + libFuzzer; configured here if needed, or
# in $LMHLS_ASAN_BUILD_DIR). New corpus entries and crash artifacts go to <build>/fuzz/work/<name>/;
# the repository's seed corpus (fuzz/corpus/) and regression inputs (fuzz/regressions/) are read only.
# A finding makes the script exit 1 and prints the artifact path: copy it to fuzz/regressions/<name>/ once
# fixed, so fuzz_replay.<name> keeps it fixed in the normal suite.
#
# Limits, per input: 60 s (-timeout; generous because a niced run on a loaded shared machine can be
# descheduled for several seconds, which a wall-clock alarm would report as a hang), 128 MB per allocation (-malloc_limit_mb: inputs are at most 8 kB,
# so a reader that allocates more trusted a lying count), 2 GB resident (-rss_limit_mb, libFuzzer's default).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
harnesses=(match_file bal pairs_list image_header rfm_kernel ba_kernel colmap_model colmap_database)

run_one() {  # name binary limit-flag work -> prints "executions cov ft" or fails
  local name="$1" bin="$2" limit="$3" work="$4"
  mkdir -p "$work/corpus" "$work/artifacts"
  local dict=() len=()
  [ -f "$root/fuzz/dict/$name.dict" ] && dict=(-dict="$root/fuzz/dict/$name.dict")
  # Text inputs: 1 kB holds dozens of lines, enough for every parser state; longer only repeats lines.
  # colmap_model: the three files of a small model (seeds up to 1.2 kB); colmap_database: SQLite files of
  # 512-byte pages (seeds up to 7 kB; the schema alone takes 12 pages), room for a few more pages.
  case "$name" in
    match_file|pairs_list) len=(-max_len=1024) ;;
    colmap_model) len=(-max_len=2048) ;;
    colmap_database) len=(-max_len=8192) ;;
  esac
  local seeds=("$root/fuzz/corpus/$name")
  [ -d "$root/fuzz/regressions/$name" ] && seeds+=("$root/fuzz/regressions/$name")
  local log="$work/fuzz.log" rc=0
  # LMHLS_FUZZ_SEED fixes libFuzzer's mutation sequence (the ctest short runs set 1, so CI tries the same
  # inputs every time and a finding there is reproducible); unset, each run explores a new sequence.
  local seed=()
  [ -n "${LMHLS_FUZZ_SEED:-}" ] && seed=(-seed="$LMHLS_FUZZ_SEED")
  "$bin" $limit "${seed[@]}" -timeout=60 -malloc_limit_mb=128 -print_final_stats=1 -artifact_prefix="$work/artifacts/" \
    "${dict[@]}" "${len[@]}" "$work/corpus" "${seeds[@]}" >"$log" 2>&1 || rc=$?
  local execs cov ft
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  cov=$(grep -oE 'cov: [0-9]+' "$log" | tail -1 | cut -d' ' -f2)
  ft=$(grep -oE 'ft: [0-9]+' "$log" | tail -1 | cut -d' ' -f2)
  if [ "$rc" -ne 0 ]; then
    echo "fuzz: $name: FINDING (exit $rc); log $log; artifacts:" >&2
    ls "$work/artifacts" >&2 || true
    grep -E "ERROR|property violated|SUMMARY|runtime error" "$log" | head -5 >&2 || true
    echo "${execs:-?} ${cov:-?} ${ft:-?} FINDING"
    return 1
  fi
  echo "${execs:-?} ${cov:-?} ${ft:-?} none"
}

if [ "${1:-}" = "--one" ]; then
  [ $# -eq 5 ] || { echo "usage: $0 --one NAME BINARY SECONDS WORKDIR" >&2; exit 2; }
  one_limit="-max_total_time=$4"; [ "${4#runs:}" != "$4" ] && one_limit="-runs=${4#runs:}"
  start=$(date +%s)
  out=$(run_one "$2" "$3" "$one_limit" "$5") || { echo "$2: $out"; exit 1; }
  read -r execs cov ft _ <<<"$out"
  echo "fuzz $2: $execs executions in $(( $(date +%s) - start )) s, cov $cov, ft $ft, no finding"
  exit 0
fi

limit="-max_total_time=${1:-60}"; what="${1:-60} s each"
if [ "${1:-}" = "--runs" ]; then limit="-runs=${2:?--runs N}"; what="$2 executions each"; fi

build="${LMHLS_ASAN_BUILD_DIR:-$root/build-asan}"
if [ ! -f "$build/CMakeCache.txt" ]; then
  CMAKE_CXX_COMPILER_LAUNCHER="${CMAKE_CXX_COMPILER_LAUNCHER:-$(command -v ccache || true)}" \
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1" -DLMHLS_SANITIZE=ON -DLMHLS_FUZZ=ON >/dev/null
fi
cmake --build "$build" -j "$(nproc)" --target $(printf 'fuzz_%s ' "${harnesses[@]}") >/dev/null

echo "fuzzing: $what ($(date -u +%FT%TZ), $(nproc) cores; ASan + UBSan + libFuzzer, clang $(clang++ -dumpversion))"
printf '| %-13s | %12s | %6s | %6s | %-8s | %7s |\n' harness executions cov ft findings time
printf '|%s|%s|%s|%s|%s|%s|\n' --------------- -------------- -------- -------- ---------- ---------
# LMHLS_FUZZ_JOBS=N runs N harnesses at a time (default 1); rows print in harness order either way.
jobs="${LMHLS_FUZZ_JOBS:-1}"
rows="$build/fuzz/work/rows"; mkdir -p "$rows"
one_row() {
  local name="$1" start out execs cov ft finding
  start=$(date +%s)
  out=$(run_one "$name" "$build/fuzz/fuzz_$name" "$limit" "$build/fuzz/work/$name") || true
  read -r execs cov ft finding <<<"$out"
  printf '| %-13s | %12s | %6s | %6s | %-8s | %6ss |\n' "$name" "$execs" "$cov" "$ft" "$finding" \
    "$(( $(date +%s) - start ))" >"$rows/$name"
}
for name in "${harnesses[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do sleep 1; done
  one_row "$name" &
done
wait
status=0
for name in "${harnesses[@]}"; do
  cat "$rows/$name"
  grep -q FINDING "$rows/$name" && status=1
done
exit $status
