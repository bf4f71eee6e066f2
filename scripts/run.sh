#!/usr/bin/env bash
# Sets up, builds and runs the main job on this machine only (localhost-only
# DDS transport, random domain): the camera service on the synthetic scene
# (config/scenes/demo.yaml, matched with StereoBM), the tilt service
# (simulated), the obstacle service, and the terminal grid viewer, which also
# writes PNG snapshots of the grid and the XH-map to ${XHMAP_SNAPSHOT_DIR:-out}.
# Ctrl-C stops everything cleanly. Extra arguments go to the viewer.
#
# scripts/run.sh --foxglove [VIEWER ARGS...] also starts xhmap-foxglove on
# 127.0.0.1:${XHMAP_FOXGLOVE_PORT:-8765}: the live view in a browser at
# http://127.0.0.1:8765/ and Foxglove's "Open connection" at ws://127.0.0.1:8765.
#
# scripts/run.sh --paper [VIEWER ARGS...] runs the paper's system instead:
# the services with config/paper/*.yaml (README, "The paper's system"); the
# viewer then also writes disc_map.png. The two flags combine, in any order.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${XHMAP_BUILD_DIR:-$root/build}"
foxglove=0
config="config"
while [ $# -gt 0 ]; do
  case "$1" in
    --foxglove) foxglove=1 ;;
    --paper) config="config/paper" ;;
    *) break ;;
  esac
  shift
done

bash "$root/scripts/build.sh"

export FASTRTPS_DEFAULT_PROFILES_FILE="$root/qos_profiles/xhmap_profiles.xml"
export ROS_DOMAIN_ID="${ROS_DOMAIN_ID:-$(( (RANDOM % 100) + 100 ))}"
# The demo stays on this machine unless the caller asks for more.
export ROS_AUTOMATIC_DISCOVERY_RANGE="${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}"
snapshots="${XHMAP_SNAPSHOT_DIR:-$root/out}"
mkdir -p "$snapshots"
logs="$(mktemp -d)"
echo "run: $config/*.yaml, domain $ROS_DOMAIN_ID, discovery range $ROS_AUTOMATIC_DISCOVERY_RANGE; service logs in $logs; Ctrl-C to stop"

pids=()
cleanup() {
  trap - INT TERM EXIT
  for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  wait 2>/dev/null || true
}
trap cleanup INT TERM EXIT

cd "$root"
"$build/services/tilt/xhmap-tilt" --config "$config/tilt.yaml" >"$logs/tilt.log" 2>&1 &
pids+=($!)
"$build/services/obstacle/xhmap-obstacles" --config "$config/obstacle.yaml" >"$logs/obstacles.log" 2>&1 &
pids+=($!)
"$build/services/camera/xhmap-camera" --config "$config/camera.yaml" >"$logs/camera.log" 2>&1 &
pids+=($!)
if [ "$foxglove" -eq 1 ]; then
  port="${XHMAP_FOXGLOVE_PORT:-8765}"
  "$build/clients/foxglove/xhmap-foxglove" --port "$port" >"$logs/foxglove.log" 2>&1 &
  pids+=($!)
  echo "run: live view at http://127.0.0.1:$port/, Foxglove at ws://127.0.0.1:$port"
fi
"$build/clients/grid_viewer/xhmap-grid-viewer" --snapshots "$snapshots" "$@"
