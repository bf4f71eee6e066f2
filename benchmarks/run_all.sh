#!/usr/bin/env bash
# Runs every benchmark and writes one table of figures against their
# targets, with the kernel set and CPU that gave each, as JSON and Markdown:
# out/benchmarks/results.json and results.md (benchmarks/run_all.py).
#
# usage: benchmarks/run_all.sh [--processes N] [--no-services] [--build DIR] [--out DIR]
#                              [--data DIR]
# Builds the release tree first (scripts/build.sh) unless --build names a
# built one. The KITTI frames are read from ../shared/data beside the
# checkout (--data), and skipped without them. Takes about 5 minutes: the
# XH benchmark runs in 3 processes, the service benchmarks start the
# services on a random domain of this machine only.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
built=0
for arg in "$@"; do
  if [ "$arg" = "--build" ]; then built=1; fi
done
if [ "$built" = 0 ]; then bash "$root/scripts/build.sh"; fi
export ROS_LOCALHOST_ONLY=1
exec python3 "$root/benchmarks/run_all.py" "$@"
