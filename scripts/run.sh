#!/usr/bin/env bash
# Sets up, builds and runs the main job on this machine only (localhost-only
# DDS transport): a grid publisher and the terminal grid viewer.
# Ctrl-C stops everything cleanly.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${XHMAP_BUILD_DIR:-$root/build}"

bash "$root/scripts/build.sh"

export FASTRTPS_DEFAULT_PROFILES_FILE="$root/qos_profiles/xhmap_profiles.xml"
export ROS_DOMAIN_ID="${ROS_DOMAIN_ID:-$(( (RANDOM % 100) + 100 ))}"
export ROS_LOCALHOST_ONLY=1
echo "run: domain $ROS_DOMAIN_ID, localhost only; Ctrl-C to stop"

pids=()
cleanup() {
  trap - INT TERM EXIT
  for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  wait 2>/dev/null || true
}
trap cleanup INT TERM EXIT

"$build/clients/grid_demo/xhmap-grid-demo" --rate 5 &
pids+=($!)
"$build/clients/grid_viewer/xhmap-grid-viewer" "$@"
