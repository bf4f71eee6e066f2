#!/usr/bin/env bash
# Service-level figures, all on this machine (localhost-only profile):
#  1. disparity published at 30 Hz -> grid received in another process,
#     against the raw DDS latency of the same payload (same run); with data
#     sharing as the camera publishes, then through the transports only (as
#     readers that do not share memory receive it);
#  2. the obstacle service's sustained rate: frames published at rising
#     rates, grids received per second;
#  3. resident memory of each service while the demo runs;
#  4. the cost of DDS Security: the latency of (1) with every participant
#     secured (a keystore of scripts/security.sh in a temporary folder),
#     against a plain run right before it, as the ratio secured / plain;
#  5. the camera service at full rate: config/camera.yaml (the demo scene's
#     stereo pair rendered, rectified and matched with StereoBM) with no
#     rate limit (rate_hz 1000), the obstacle service, and the grids per
#     second a viewer receives, with the disparity frames per second.
# usage: benchmarks/services/run_service_benchmarks.sh [BUILD_DIR]
#        benchmarks/services/run_service_benchmarks.sh --security-only [BUILD_DIR]
#        benchmarks/services/run_service_benchmarks.sh --camera-only [BUILD_DIR]
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
only=""
case "${1:-}" in
  --security-only | --camera-only) only="$1"; shift ;;
esac
build="${1:-$root/build}"
export FASTRTPS_DEFAULT_PROFILES_FILE="$root/qos_profiles/xhmap_profiles.xml"
export ROS_LOCALHOST_ONLY=1
cd "$root"
probe="$build/benchmarks/services/xhmap_latency_probe"
# Stops and reaps the processes in 'pids', on any exit.
pids=()
keys=""  # the keystore folder of part 4, removed at the end
cleanup() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
  wait 2>/dev/null
  if [ -n "$keys" ]; then rm -rf "$keys"; fi
}
trap cleanup EXIT
trap 'exit 1' INT TERM

# A random free domain, from the range every test uses (tests/support).
pick_domain() { PYTHONPATH="$root/tests/support" python3 -m xhmap_testing.domains; }

# Options of the publishing probe (run_latency).
publish_options=()

# run_latency RATE SECONDS [KEYSTORE]: prints the probe's summary; with a
# KEYSTORE every participant is secured (the publisher in the camera's
# enclave, the measuring probe in one that reads disparity and grids). A
# subshell (its callers take its output) with its own 'pids' and traps, so
# that its processes are stopped when it ends, however it ends.
run_latency() (
  pids=()
  keys=""  # the caller's to remove
  local domain result obstacles measure publisher_enclave="" measure_enclave=""
  if [ -n "${3:-}" ]; then
    export ROS_SECURITY_ENABLE=true ROS_SECURITY_STRATEGY=Enforce ROS_SECURITY_KEYSTORE="$3"
    publisher_enclave=/xhmap/camera
    measure_enclave=/benchmark/latency
  fi
  domain="$(pick_domain)"
  result="$(mktemp /tmp/xhmap_latency_XXXXXX)"
  trap 'cleanup; rm -f "$result"' EXIT
  trap 'exit 1' INT TERM
  "$build/services/obstacle/xhmap-obstacles" --config config/obstacle.yaml --domain "$domain" \
    > /dev/null 2>&1 &
  obstacles=$!
  pids+=("$obstacles")
  ROS_SECURITY_ENCLAVE_OVERRIDE="$measure_enclave" \
    "$probe" measure --domain "$domain" --seconds "$(( $2 + 4 ))" > "$result" &
  measure=$!
  pids+=("$measure")
  sleep 1
  ROS_SECURITY_ENCLAVE_OVERRIDE="$publisher_enclave" \
    "$probe" publish --domain "$domain" --rate "$1" --seconds "$2" "${publish_options[@]}" > /dev/null
  wait "$measure"
  kill -TERM "$obstacles" 2>/dev/null
  wait "$obstacles" 2>/dev/null
  pids=()
  cat "$result"
)

# The median [ms] of a run_latency summary line starting with $1.
median_of() { sed -n "s/^$1.*median \([0-9.]*\) ms.*/\1/p"; }

security_cost() {
  echo "== 4. DDS Security: latency at 30 Hz, plain then secured"
  keys="$(mktemp -d /tmp/xhmap_bench_keys_XXXXXX)"
  bash "$root/scripts/security.sh" demo "$keys/ks" &&
    bash "$root/scripts/security.sh" create-enclave "$keys/ks" /benchmark/latency \
      --subscribe rt/stereo/disparity --subscribe rt/obstacles/grid || return 1
  local plain secured
  plain="$(run_latency 30 10)"
  secured="$(run_latency 30 10 "$keys/ks")"
  echo "-- plain"
  echo "$plain"
  echo "-- secured (PKI-DH, signed RTPS, encrypted discovery, data and metadata)"
  echo "$secured"
  local what
  for what in "raw disparity" "disparity -> grid"; do
    awk -v what="$what" -v p="$(echo "$plain" | median_of "$what")" \
        -v s="$(echo "$secured" | median_of "$what")" 'BEGIN {
      if (p > 0 && s > 0) printf "%-18s median secured / plain = %.2f (%.3f / %.3f ms)\n", what, s / p, s, p
      else printf "%-18s: no figure (plain %s, secured %s)\n", what, p, s }'
  done
}

# The camera of config/camera.yaml as fast as it goes, the obstacle service,
# and the probe counting what arrives over SECONDS after a warm-up.
camera_rate() (
  pids=()
  local seconds=10 domain work
  domain="$(pick_domain)"
  work="$(mktemp -d /tmp/xhmap_camera_rate_XXXXXX)"
  trap 'cleanup; rm -rf "$work"' EXIT
  trap 'exit 1' INT TERM
  sed -e 's/^  rate_hz: .*/  rate_hz: 1000.0/' \
      -e "s|file: scenes/demo.yaml|file: $root/config/scenes/demo.yaml|" config/camera.yaml \
      > "$work/camera.yaml"
  "$build/services/obstacle/xhmap-obstacles" --config config/obstacle.yaml --domain "$domain" \
    > /dev/null 2>&1 & pids+=($!)
  "$build/services/camera/xhmap-camera" --config "$work/camera.yaml" --domain "$domain" \
    > "$work/camera.log" 2>&1 & pids+=($!)
  sleep 3
  "$probe" measure --domain "$domain" --seconds "$seconds" > "$work/measure.txt"
  awk -v s="$seconds" '/^grids received:/ {
      gsub(",", "", $3)
      printf "camera at full rate: %.1f grids/s at the viewer, %.1f disparity frames/s (target >= 60 grids/s)\n", $3 / s, $7 / s }' \
    "$work/measure.txt"
  grep -q "^grids received:" "$work/measure.txt" || { cat "$work/measure.txt" "$work/camera.log"; echo "camera at full rate: no figure"; }
)

if [ "$only" = --security-only ]; then
  security_cost
  exit $?
fi
if [ "$only" = --camera-only ]; then
  echo "== 5. the camera service at full rate"
  camera_rate
  exit $?
fi

echo "== 1. latency at 30 Hz, data sharing"
run_latency 30 10
echo "== 1. latency at 30 Hz, transports only"
publish_options=(--no-data-sharing)
run_latency 30 10
publish_options=()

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
# Stopped before the camera's rate is measured: left running, the demo
# camera's 30 Hz rendering shared the 2 cores with it (14 against 36 grids/s).
for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
for p in "${pids[@]}"; do wait "$p" 2>/dev/null; done
pids=()

echo "== 5. the camera service at full rate"
camera_rate

security_cost
