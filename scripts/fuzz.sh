#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz (clang, ASan + UBSan) and runs
# each one, by default to 1,000,000 inputs, then prints per target the
# inputs run, the crashes (sanitizer reports, broken checks, timeouts, out
# of memory: each saves its input) and the time taken. Exit status 1 when
# any target crashed (the reproducers are listed; a target that failed
# without saving one counts as one crash), 2 on bad arguments.
#
#   scripts/fuzz.sh [--time SECONDS | --runs N] [--jobs J] [--keep-going] [--no-build]
#                   [TARGET...]
#
#   --time S      run each target for S seconds instead of a number of inputs
#   --runs N      inputs per target (default 1000000)
#   --jobs J      targets fuzzed at the same time (default 1)
#   --keep-going  after a finding, go on fuzzing the target (libFuzzer's fork
#                 mode) until its inputs or time are used up, saving each
#                 crashing input; without it a target stops at its first
#   --no-build    run the targets as built, without building first
#   TARGET        names as in tests/fuzz/CMakeLists.txt (config, imu, ...);
#                 default all
#
# Build folder: ${XHMAP_SANITIZE_BUILD_DIR:-build-sanitize}, the sanitized
# tree of scripts/build.sh --sanitize, which scripts/test.sh uses too. New
# corpus inputs stay in it (BUILD/tests/fuzz/corpus/TARGET), crashing inputs
# go to BUILD/tests/fuzz/artifacts.
# Reproduce one with: BUILD/tests/fuzz/xhmap_fuzz_TARGET ARTIFACT
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export XHMAP_SANITIZE_BUILD_DIR="${XHMAP_SANITIZE_BUILD_DIR:-$root/build-sanitize}"
build="$XHMAP_SANITIZE_BUILD_DIR"

usage() {
  sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d; s/^# \{0,1\}//' >&2
  exit "${1:-2}"
}

runs=1000000
seconds=""
jobs=1
keep_going=0
build_first=1
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --time) [ $# -ge 2 ] || usage; seconds="$2"; shift 2 ;;
    --runs) [ $# -ge 2 ] || usage; runs="$2"; shift 2 ;;
    --jobs) [ $# -ge 2 ] || usage; jobs="$2"; shift 2 ;;
    --keep-going) keep_going=1; shift ;;
    --no-build) build_first=0; shift ;;
    -h|--help) usage 0 ;;
    -*) echo "fuzz.sh: unknown option $1" >&2; usage ;;
    *) targets+=("$1"); shift ;;
  esac
done
for n in "$runs" "$jobs" ${seconds:+"$seconds"}; do
  [[ "$n" =~ ^[1-9][0-9]*$ ]] || { echo "fuzz.sh: '$n' is not a positive integer" >&2; exit 2; }
done

if [ "$build_first" -eq 1 ]; then bash "$root/scripts/build.sh" --sanitize xhmap_fuzzers; fi

listing="$build/tests/fuzz/targets"
if [ "${#targets[@]}" -eq 0 ]; then
  mapfile -t targets < <(ls "$listing")
fi
for t in "${targets[@]}"; do
  [ -f "$listing/$t" ] || { echo "fuzz.sh: no fuzz target '$t' (have: $(ls "$listing" | tr '\n' ' '))" >&2; exit 2; }
done

artifacts="$build/tests/fuzz/artifacts"
logs="$build/tests/fuzz/logs"
mkdir -p "$artifacts" "$logs"

# Runs one target; writes "name runs crashes seconds" to its .result file.
fuzz_one() {
  local name="$1"
  local exe work seeds=()
  { read -r exe; read -r work; mapfile -t seeds; } < "$listing/$name"
  mkdir -p "$work"
  local limit=(-runs="$runs")
  if [ -n "$seconds" ]; then limit=(-max_total_time="$seconds"); fi
  local mode=()
  if [ "$keep_going" -eq 1 ]; then
    mode=(-fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1)
  fi
  local stamp="$logs/$name.start"
  touch "$stamp"
  local start end status=0
  start=$EPOCHREALTIME
  "$exe" "${limit[@]}" "${mode[@]}" -timeout=25 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$artifacts/$name-" "$work" "${seeds[@]}" > "$logs/$name.log" 2>&1 || status=$?
  end=$EPOCHREALTIME
  local executed crashes
  # Plain mode prints its total once; fork mode reports per job and in its
  # progress lines (#N), of which the last holds the total.
  executed=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$logs/$name.log" | tail -1 | grep -o '[0-9]*$' || true)
  if [ "$keep_going" -eq 1 ] || [ -z "$executed" ]; then
    executed=$(grep -o '^#[0-9]*' "$logs/$name.log" | tail -1 | tr -d '#' || true)
  fi
  # Slow inputs (slow-unit-*) are saved too, but are no crash.
  crashes=$(find "$artifacts" -maxdepth 1 -name "$name-*" ! -name "$name-slow-unit-*" \
    -newer "$stamp" | wc -l)
  if [ "$status" -ne 0 ] && [ "$crashes" -eq 0 ]; then crashes=1; fi
  awk -v n="$name" -v e="${executed:-0}" -v f="$crashes" -v s="$start" -v t="$end" \
    'BEGIN { printf "%s %s %s %.0f\n", n, e, f, t - s }' > "$logs/$name.result"
}

for t in "${targets[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || true; done
  echo "fuzz.sh: $t (log $logs/$t.log)"
  fuzz_one "$t" &
done
wait

failed=0
printf '\n%-18s %12s %9s %9s\n' target executions crashes seconds
for t in "${targets[@]}"; do
  read -r name executed crashes took < "$logs/$t.result"
  printf '%-18s %12s %9s %9s\n' "$name" "$executed" "$crashes" "$took"
  if [ "$crashes" -ne 0 ]; then
    failed=1
    find "$artifacts" -maxdepth 1 -name "$t-*" ! -name "$t-slow-unit-*" -newer "$logs/$t.start" |
      sed 's/^/    /'
  fi
done
exit "$failed"
