#!/usr/bin/env bash
# Service-level figures, all on this machine (localhost-only profile):
#  1. disparity published at 30 Hz -> grid received in another process,
#     against the raw DDS latency of the same payload (same run);
#  2. the obstacle service's sustained rate: frames published at rising
#     rates, grids received per second;
#  3. resident memory of each service while the demo runs.
# usage: benchmarks/services/run_service_benchmarks.sh [BUILD_DIR]
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$root/build}"
export FASTRTPS_DEFAULT_PROFILES_FILE="$root/qos_profiles/xhmap_profiles.xml"
export ROS_LOCALHOST_ONLY=1
cd "$root"
probe="$build/benchmarks/services/xhmap_latency_probe"
# Stops and reaps the processes in 'pids', on any exit.
pids=()
cleanup() { for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done; wait 2>/dev/null; }
trap cleanup EXIT
trap 'exit 1' INT TERM

# A random free domain, from the range every test uses (tests/support).
pick_domain() { PYTHONPATH="$root/tests/support" python3 -m xhmap_testing.domains; }

# run_latency RATE SECONDS: prints the probe's summary. A subshell (its
# callers take its output) with its own 'pids' and traps, so that its
# processes are stopped when it ends, however it ends.
run_latency() (
  pids=()
  local domain result obstacles measure
  domain="$(pick_domain)"
  result="$(mktemp /tmp/xhmap_latency_XXXXXX)"
  trap 'cleanup; rm -f "$result"' EXIT
  trap 'exit 1' INT TERM
  "$build/services/obstacle/xhmap-obstacles" --config config/obstacle.yaml --domain "$domain" \
    > /dev/null 2>&1 &
  obstacles=$!
  pids+=("$obstacles")
  "$probe" measure --domain "$domain" --seconds "$(( $2 + 4 ))" > "$result" &
  measure=$!
  pids+=("$measure")
  sleep 1
  "$probe" publish --domain "$domain" --rate "$1" --seconds "$2" > /dev/null
  wait "$measure"
  kill -TERM "$obstacles" 2>/dev/null
  wait "$obstacles" 2>/dev/null
  pids=()
  cat "$result"
)

echo "== 1. latency at 30 Hz"
run_latency 30 10

echo "== 2. sustained rate"
for rate in 30 60 120 240; do
  grids=$(run_latency "$rate" 5 | sed -n 's/^grids received: \([0-9]*\).*/\1/p')
  awk -v r="$rate" -v g="${grids:-0}" 'BEGIN { printf "published %3d Hz for 5 s: %5.1f grids/s (%3.0f%%)\n", r, g / 5, 100 * g / (5 * r) }'
done

echo "== 3. resident memory of the demo services"
domain="$(pick_domain)"
"$build/services/tilt/xhmap-tilt" --config config/tilt.yaml --domain "$domain" >/dev/null 2>&1 & pids+=($!)
"$build/services/obstacle/xhmap-obstacles" --config config/obstacle.yaml --domain "$domain" >/dev/null 2>&1 & pids+=($!)
"$build/services/camera/xhmap-camera" --config config/camera.yaml --domain "$domain" >/dev/null 2>&1 & pids+=($!)
sleep 6
# Resident = anonymous (heap, stacks) + file-backed (program and shared
# libraries) + shared memory (the Fast DDS SHM segment, shared with peers).
for p in "${pids[@]}"; do
  if [ ! -r "/proc/$p/status" ]; then echo "process $p ended before the measurement"; continue; fi
  awk -v name="$(ps -o comm= -p "$p")" '
    /^VmRSS:/ { rss = $2 } /^RssAnon:/ { anon = $2 } /^RssFile:/ { file = $2 } /^RssShmem:/ { shm = $2 }
    END { printf "%-16s %6.1f MB resident (target <= 64 MB): anon %.1f, file %.1f, shmem %.1f MB\n",
                 name, rss / 1024, anon / 1024, file / 1024, shm / 1024 }' "/proc/$p/status"
done
