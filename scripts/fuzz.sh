#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, clang, ASan + UBSan, build-fuzz/) and runs each for at least
# RUNS executions (default 1,000,000), starting from its committed seed corpus fuzz/corpus/TARGET/
# and its dictionary fuzz/dict/TARGET.dict. New inputs go to build-fuzz/corpus/TARGET/ (the
# committed corpus is only read); crashes are written as build-fuzz/artifacts/TARGET/crash-*.
# A summary line per target (executions, crashes, slow units, cov/ft of libFuzzer's final stats, corpus) is
# written to SUMMARY (default build-fuzz/fuzz-summary.txt); full logs in build-fuzz/logs/.
#
#   scripts/fuzz.sh [--runs N] [--max-time S] [--jobs J] [--replay] [--no-build] [--summary FILE]
#                   [TARGET...]
#
# --max-time S stops each target after S seconds even when RUNS is not reached (then it counts
# as failed to reach RUNS in the exit status; the summary shows how far it got).
# --replay runs each target once over its committed corpus only (seconds once built; not a CI
# stage: make test-asan replays the same corpora through fuzz_replay.*, see fuzz/README.md).
# --jobs J runs J targets at a time (default 1; the machine is shared). Everything runs under
# nice -n 10. The exit status is 1 when any target crashed or failed to reach RUNS.
set -euo pipefail
cd "$(dirname "$0")/.."

RUNS=1000000
JOBS=1
REPLAY=0
BUILD_FIRST=1
MAX_TIME=0
BUILD=${FUZZ_BUILD:-build-fuzz}
SUMMARY=""
TARGETS=()
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) RUNS=$2; shift 2 ;;
    --jobs) JOBS=$2; shift 2 ;;
    --replay) REPLAY=1; shift ;;
    --no-build) BUILD_FIRST=0; shift ;;
    --max-time) MAX_TIME=$2; shift 2 ;;
    --summary) SUMMARY=$2; shift 2 ;;
    -h|--help) sed -n '2,17p' "$0"; exit 0 ;;
    -*) echo "fuzz.sh: unknown option $1" >&2; exit 2 ;;
    *) TARGETS+=("$1"); shift ;;
  esac
done
[ -n "$SUMMARY" ] || SUMMARY=$BUILD/fuzz-summary.txt
if [ ${#TARGETS[@]} -eq 0 ]; then
  for d in fuzz/corpus/*/; do TARGETS+=("$(basename "$d")"); done
fi

# The largest input each target is given (bytes): about its largest seed (a larger seed is cut
# to this); longer inputs repeat the same loops over more elements, and shorter ones run faster.
max_len() {
  case "$1" in
    summary) echo 6144 ;;
    instance|scene|safetensors|run_record|study) echo 4096 ;;
    *) echo 2048 ;;
  esac
}

command -v clang++ >/dev/null || { echo "fuzz.sh: clang++ is needed (apt-get install clang)" >&2; exit 2; }
if [ ! -f "$BUILD/CMakeCache.txt" ]; then
  CC=clang CXX=clang++ cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DFORMBENCH_FUZZ=ON \
    -DFORMBENCH_BUILD_TESTS=OFF >/dev/null
fi
bins=()
for t in "${TARGETS[@]}"; do bins+=("fuzz_$t"); done
[ "$BUILD_FIRST" = 0 ] || nice -n 10 cmake --build "$BUILD" -j 2 --target "${bins[@]}"

. scripts/sanitizer_env.sh
# One scratch directory for this run, under which every target process makes its
# formbench-fuzz-PID folder (fuzz/fuzz_common.h). A target removes its own at exit, but not when
# it is killed (libFuzzer's -timeout and -rss_limit_mb exits, a crash, timeout(1), Ctrl-C): the
# trap removes the run's folder whatever ends the script, after stopping the targets still running
# (each runs in its own process group, set -m). Only SIGKILL of the script itself escapes the trap;
# the next run removes such leftovers (formbench-fuzz-run-PID whose PID is gone).
scratch_parent=${FORMBENCH_FUZZ_TMP:-}
if [ -z "$scratch_parent" ]; then
  if [ -w /dev/shm ]; then scratch_parent=/dev/shm; else scratch_parent=${TMPDIR:-/tmp}; fi
fi
for old in "$scratch_parent"/formbench-fuzz-run-*; do
  [ -d "$old" ] || continue
  kill -0 "${old##*-}" 2>/dev/null || rm -rf "$old"
done
FORMBENCH_FUZZ_TMP=$scratch_parent/formbench-fuzz-run-$$
mkdir -p "$FORMBENCH_FUZZ_TMP"
export FORMBENCH_FUZZ_TMP
set -m
stop_targets() {
  local p
  for p in $(jobs -p); do kill -TERM -- "-$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
}
cleanup() { rm -rf "$FORMBENCH_FUZZ_TMP"; }
trap cleanup EXIT
trap 'stop_targets; cleanup; trap - INT; kill -INT $$' INT
trap 'stop_targets; cleanup; trap - TERM; kill -TERM $$' TERM
# libFuzzer reports leaks itself (-detect_leaks=1); the deadly-signal handler must see aborts.
export ASAN_OPTIONS="${ASAN_OPTIONS/abort_on_error=1/abort_on_error=0}"
mkdir -p "$BUILD/logs" "$BUILD/artifacts" "$BUILD/corpus"

run_one() {
  local t=$1 bin=$BUILD/fuzz/fuzz_$1 log=$BUILD/logs/$1.log seeds=fuzz/corpus/$1
  local dict=()
  [ -f "fuzz/dict/$t.dict" ] && dict=(-dict="fuzz/dict/$t.dict")
  mkdir -p "$BUILD/artifacts/$t"
  local status=0
  if [ "$REPLAY" = 1 ]; then
    nice -n 10 "$bin" -runs=0 -rss_limit_mb=2048 -timeout=30 "${dict[@]}" \
      -artifact_prefix="$BUILD/artifacts/$t/" "$seeds" >"$log" 2>&1 || status=$?
  else
    mkdir -p "$BUILD/corpus/$t"
    # -runs counts executions after the corpus is loaded; -timeout: an input slower than 10 s is
    # a finding (a hang); -rss_limit_mb: one input using more than 2 GB is one too.
    nice -n 10 "$bin" -runs="$RUNS" -max_len="$(max_len "$t")" -timeout=10 -rss_limit_mb=2048 \
      -max_total_time="$MAX_TIME" -print_final_stats=1 "${dict[@]}" -artifact_prefix="$BUILD/artifacts/$t/" \
      "$BUILD/corpus/$t" "$seeds" >"$log" 2>&1 || status=$?
  fi
  local execs cov ft crashes slow corpus
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  [ -n "$execs" ] || execs=$(grep -o 'Executed [0-9]* inputs\|#[0-9]*' "$log" | tail -1 | tr -dc 0-9)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | tr -dc 0-9)
  ft=$(grep -o 'ft: [0-9]*' "$log" | tail -1 | tr -dc 0-9)
  # libFuzzer's slow-unit-* files are inputs that took over -report_slow_units seconds of wall
  # time (on a loaded machine, often the scheduler's doing): listed apart, not as crashes.
  crashes=$(find "$BUILD/artifacts/$t" -type f ! -name 'slow-unit-*' | wc -l)
  slow=$(find "$BUILD/artifacts/$t" -type f -name 'slow-unit-*' | wc -l)
  if [ "$REPLAY" = 1 ]; then
    corpus=$(find "$seeds" -type f | wc -l)
  else
    corpus=$(find "$BUILD/corpus/$t" "$seeds" -type f | wc -l)
  fi
  printf '%-18s status %-3s executions %-9s crashes %-3s slow %-3s cov %-6s ft %-6s corpus %s\n' \
    "$t" "$status" "${execs:-?}" "$crashes" "$slow" "${cov:-?}" "${ft:-?}" "$corpus" >>"$SUMMARY.tmp"
  if [ "$status" != 0 ]; then
    echo "fuzz.sh: $t failed (status $status); log $log:" >&2
    grep -m 5 -E 'ERROR|runtime error|SUMMARY|terminate|what\(\)' "$log" >&2 || tail -5 "$log" >&2
  fi
  [ "$status" = 0 ] && { [ "$REPLAY" = 1 ] || [ "${execs:-0}" -ge "$RUNS" ]; }
}

rm -f "$SUMMARY.tmp"
fail=0
running=0
pids=()
for t in "${TARGETS[@]}"; do
  run_one "$t" &
  pids+=($!)
  running=$((running + 1))
  if [ "$running" -ge "$JOBS" ]; then
    wait "${pids[0]}" || fail=1
    pids=("${pids[@]:1}")
    running=$((running - 1))
  fi
done
for p in "${pids[@]}"; do wait "$p" || fail=1; done
{ echo "# scripts/fuzz.sh $(date -u +%FT%TZ) runs=$RUNS replay=$REPLAY rev=$(git rev-parse --short HEAD)"
  sort "$SUMMARY.tmp"; } >"$SUMMARY"
rm -f "$SUMMARY.tmp"
cat "$SUMMARY"
exit $fail
