#!/usr/bin/env bash
# Scores the obstacle grid against LiDAR ground truth on a folder of KITTI
# stereo frames (NNNNNN_10_left.png, NNNNNN_10_right.png,
# NNNNNN_10_disp_noc.png): matches each pair with the preset's camera
# matcher (xhmap-match), then runs xhmap-evaluate on the matched and the
# LiDAR disparities. Prints precision and recall per frame and range bin and
# writes the disparities and one overlay PNG per frame to OUT.
#
# Usage: scripts/evaluate.sh KITTI_FOLDER [OUT]   (OUT defaults to out/evaluation)
# XHMAP_BUILD_DIR (default build/) holds the built programs; XHMAP_PRESET
# (default config/kitti) the camera.yaml, pipeline.yaml and evaluation.yaml.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${XHMAP_BUILD_DIR:-$root/build}"
preset="${XHMAP_PRESET:-$root/config/kitti}"
if [ $# -lt 1 ] || [ $# -gt 2 ]; then
  echo "usage: scripts/evaluate.sh KITTI_FOLDER [OUT]" >&2
  exit 2
fi
data="$1"
out="${2:-$root/out/evaluation}"
match="$build/services/camera/stereo/xhmap-match"
evaluate="$build/services/obstacle/evaluation/xhmap-evaluate"
for program in "$match" "$evaluate"; do
  if [ ! -x "$program" ]; then
    echo "evaluate: $program is not built (cmake --build $build --target xhmap-match xhmap-evaluate)" >&2
    exit 2
  fi
done
shopt -s nullglob
lefts=("$data"/*_10_left.png)
if [ "${#lefts[@]}" -eq 0 ]; then
  echo "evaluate: $data: no *_10_left.png frames" >&2
  exit 2
fi
pairs=()
disparities=()
for left in "${lefts[@]}"; do
  stem="${left%_left.png}"
  for file in "${stem}_right.png" "${stem}_disp_noc.png"; do
    if [ ! -f "$file" ]; then
      echo "evaluate: $file is missing" >&2
      exit 2
    fi
  done
  pairs+=("$left" "${stem}_right.png")
  disparities+=("$out/$(basename "$stem").pfm" "${stem}_disp_noc.png")
done
mkdir -p "$out"
"$match" --config "$preset/camera.yaml" --output "$out" "${pairs[@]}" >/dev/null
exec "$evaluate" --pipeline "$preset/pipeline.yaml" --evaluation "$preset/evaluation.yaml" \
  --output "$out" "${disparities[@]}"
