#!/usr/bin/env bash
# Soak run of the three services, all on this machine (localhost-only
# profile, a random domain): the camera at 30 fps (the static scene's exact
# disparity), the tilt and obstacle services, a hostile publisher sending one
# malformed sample (case bad_bool) a second to rt/stereo/disparity, and the
# service probe. Samples the resident memory (VmRSS) of each service every
# 10 s; at the end prints per service the first, last and largest RSS and
# the growth from the first sample after a 30 s warm-up to the last, and
# checks:
#   - growth <= 2 MB for every service,
#   - no crash: the three services still run at the end,
#   - every malformed sample counted: the obstacle service's diagnostics
#     counter bad_samples.malformed equals what the publisher sent.
# usage: benchmarks/services/soak.sh MINUTES [BUILD_DIR]
# Exit 0 when every check passes, 1 otherwise, 2 on bad arguments.
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
minutes="${1:-}"
build="$(cd "${2:-$root/build}" 2>/dev/null && pwd)" || { echo "soak.sh: no build folder ${2:-$root/build}" >&2; exit 2; }
if ! [[ "$minutes" =~ ^[0-9]+([.][0-9]+)?$ ]] || [ "$(awk -v m="$minutes" 'BEGIN { print (m * 60 >= 45) }')" != 1 ]; then
  echo "usage: soak.sh MINUTES [BUILD_DIR]   (at least 0.75 minutes: 30 s warm-up and samples after it)" >&2
  exit 2
fi
duration_s=$(awk -v m="$minutes" 'BEGIN { printf "%d", m * 60 }')
readonly sample_period_s=10 warmup_s=30 growth_limit_kb=2048 startup_s=5

export FASTRTPS_DEFAULT_PROFILES_FILE="$root/qos_profiles/xhmap_profiles.xml"
export ROS_LOCALHOST_ONLY=1
# A random free domain, from the range every test uses (tests/support).
domain="$(PYTHONPATH="$root/tests/support" python3 -m xhmap_testing.domains)"
work="$(mktemp -d /tmp/xhmap_soak_XXXXXX)"
config="$root/tests/services"

pids=()
# Stops every process this script started: SIGTERM, SIGKILL after 10 s, and
# reaps them, on any exit.
stop_all() {
  local p deadline
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
  deadline=$(( SECONDS + 10 ))
  for p in "${pids[@]}"; do
    while kill -0 "$p" 2>/dev/null && [ "$(state_of "$p")" != Z ] && [ $SECONDS -lt $deadline ]; do
      sleep 0.1
    done
    kill -KILL "$p" 2>/dev/null
    wait "$p" 2>/dev/null
  done
  pids=()
}
trap stop_all EXIT
trap 'exit 1' INT TERM

# The process state letter of pid $1 (R, S, Z, ...), empty when it is gone.
state_of() { awk '{ sub(/^.*\) /, ""); print substr($0, 1, 1) }' "/proc/$1/stat" 2>/dev/null; }
rss_kb() { awk '/^VmRSS:/ { print $2 }' "/proc/$1/status" 2>/dev/null; }

# start NAME PROGRAM ARGS...: runs PROGRAM in the background, output in
# $work/NAME.log; sets pid_NAME.
start() {
  local name=$1; shift
  "$@" > "$work/$name.log" 2>&1 &
  pids+=($!)
  printf -v "pid_$name" '%s' "$!"
}

echo "soak: $minutes min on domain $domain, build $build"
start tilt "$build/services/tilt/xhmap-tilt" --config "$config/tilt.yaml" --domain "$domain"
start obstacles "$build/services/obstacle/xhmap-obstacles" --config "$config/obstacle.yaml" \
  --domain "$domain"
start camera "$build/services/camera/xhmap-camera" --config "$config/soak_camera.yaml" \
  --domain "$domain"
start probe "$build/tests/services/xhmap_service_probe" --domain "$domain" \
  --duration $(( duration_s + 30 ))
services=(camera tilt obstacles)
sleep "$startup_s"
# One malformed sample a second until the end of the run.
hostile_count=$(( duration_s - startup_s - 5 ))
start hostile "$build/tests/dds/xhmap_raw_publisher" --domain "$domain" \
  --topic rt/stereo/disparity --case bad_bool --count "$hostile_count" --rate 1 --linger 2

# Samples: $work/rss.txt lines "t_s camera_kb tilt_kb obstacles_kb".
start_s=$SECONDS
while :; do
  t=$(( SECONDS - start_s ))
  line="$t"
  for s in "${services[@]}"; do
    pid_var="pid_$s"
    line+=" $(rss_kb "${!pid_var}" || true)"
  done
  echo "$line" >> "$work/rss.txt"
  [ "$t" -ge "$duration_s" ] && break
  sleep $(( sample_period_s - (SECONDS - start_s) % sample_period_s ))
done

# The publisher has finished by now; wait for its SENT line.
wait "$pid_hostile" 2>/dev/null
hostile_status=$?
sleep 3  # the obstacle service's next diagnostics carry the last samples
sent=$(sed -n 's/^SENT \([0-9]*\).*/\1/p' "$work/hostile.log" | tail -1)
diag=$(grep '^DIAG name=xhmap_obstacles ' "$work/probe.log" | tail -1)
malformed=$(sed -n 's/.* bad_samples\.malformed=\([0-9]*\).*/\1/p' <<< "$diag")
grids=$(grep -c '^GRID ' "$work/probe.log")

failed=0
check() {  # check OK MESSAGE
  if [ "$1" = 1 ]; then echo "PASS $2"; else echo "FAIL $2"; failed=1; fi
}

echo
printf '%-10s %10s %10s %10s %14s\n' service "first MB" "last MB" "max MB" "growth MB"
col=2
for s in "${services[@]}"; do
  read -r first last max base < <(awk -v c="$col" -v w="$warmup_s" '
    $c != "" { if (first == "") first = $c; last = $c; if ($c > max) max = $c
               if (base == "" && $1 >= w) base = $c }
    END { print (first == "" ? 0 : first), (last == "" ? 0 : last), max + 0, (base == "" ? 0 : base) }' \
    "$work/rss.txt")
  growth=$(( last - base ))
  awk -v s="$s" -v f="$first" -v l="$last" -v m="$max" -v g="$growth" 'BEGIN {
    printf "%-10s %10.1f %10.1f %10.1f %+14.2f\n", s, f / 1024, l / 1024, m / 1024, g / 1024 }'
  eval "growth_$s=$growth base_$s=$base"
  col=$(( col + 1 ))
done
echo "(growth: last sample minus the first one after the ${warmup_s} s warm-up; a sample every" \
     "${sample_period_s} s: $work/rss.txt, with the programs' output beside it)"
echo

for s in "${services[@]}"; do
  g_var="growth_$s" b_var="base_$s"
  check "$([ "${!b_var}" -gt 0 ] && [ "${!g_var}" -le "$growth_limit_kb" ] && echo 1)" \
        "$s: RSS growth $(awk -v g="${!g_var}" 'BEGIN { printf "%.2f", g / 1024 }') MB <= 2 MB"
done
for s in "${services[@]}"; do
  pid_var="pid_$s"
  st=$(state_of "${!pid_var}")
  check "$([ -n "$st" ] && [ "$st" != Z ] && echo 1)" "$s still runs (state ${st:-gone})"
done
check "$([ "$hostile_status" = 0 ] && [ -n "$sent" ] && [ "$sent" = "$hostile_count" ] && echo 1)" \
      "the hostile publisher sent ${sent:-?} of $hostile_count malformed samples (status $hostile_status)"
check "$([ -n "$sent" ] && [ "${malformed:-x}" = "$sent" ] && echo 1)" \
      "the obstacle service counted ${malformed:-?} malformed samples of ${sent:-?} sent"
check "$([ "$grids" -ge $(( duration_s * 20 )) ] && echo 1)" \
      "the probe received $grids grids in $duration_s s (>= 20 a second)"

stop_all
sleep 0.5
# Fast DDS numbers the ports of domain D from 7400 + 250 D, 250 of them.
left=$(ls /dev/shm 2>/dev/null | awk -v lo=$(( 7400 + 250 * domain )) -v hi=$(( 7650 + 250 * domain )) '
  match($0, /fastrtps_port[0-9]+/) { n = substr($0, RSTART + 13, RLENGTH - 13) + 0
                                     if (n >= lo && n < hi) printf " %s", $0 }')
check "$([ -z "$left" ] && echo 1)" "after a clean stop no shared-memory port of domain $domain is left${left:+:$left}"
for s in "${services[@]}"; do
  if grep -qv '^removed stale Fast DDS\|^xhmap-camera: ' "$work/$s.log"; then
    echo "--- $s said:"; grep -v '^xhmap-camera: ' "$work/$s.log" | tail -5
  fi
done
[ "$failed" = 0 ] && echo "soak: PASS" || echo "soak: FAIL"
exit "$failed"
