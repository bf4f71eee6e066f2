#!/usr/bin/env bash
# Sets up, builds and runs the whole test suite: every label (unit, dds, netns,
# interop, python, docker) in the release tree; then, in the sanitized tree
# (scripts/build.sh --sanitize: clang, ASan + UBSan, libFuzzer), the labels
# unit and dds again and a short run of every fuzz target (label fuzz).
# XHMAP_TEST_SANITIZED=0 leaves the sanitized tree out.
# All DDS traffic stays on this machine: the tests use the localhost-only
# transport profile and a random domain id per run.
#
# Extra arguments go to ctest in the release tree alone, e.g.
# scripts/test.sh -L unit.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${XHMAP_BUILD_DIR:-$root/build}"
sanitized="${XHMAP_SANITIZE_BUILD_DIR:-$root/build-sanitize}"

bash "$root/scripts/build.sh"
status=0
(cd "$build" && ctest --output-on-failure --timeout 300 -j 2 "$@") || status=$?
if [ $# -gt 0 ] || [ "${XHMAP_TEST_SANITIZED:-1}" != "1" ]; then
  exit "$status"
fi

echo "test.sh: sanitized tree $sanitized"
bash "$root/scripts/build.sh" --sanitize
(cd "$sanitized" && ctest --output-on-failure --timeout 300 -j 2 -L 'unit|dds') || status=$?
(cd "$sanitized" && ctest --output-on-failure -j 2 -L fuzz) || status=$?
exit "$status"
