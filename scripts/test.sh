#!/usr/bin/env bash
# Sets up, builds and runs the whole test suite (unit, dds, interop).
# All DDS traffic stays on this machine: the tests use the localhost-only
# transport profile and a random domain id per run.
# Extra arguments go to ctest, e.g. scripts/test.sh -L unit
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${XHMAP_BUILD_DIR:-$root/build}"

bash "$root/scripts/build.sh"
cd "$build"
ctest --output-on-failure --timeout 300 -j 2 "$@"
