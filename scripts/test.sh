#!/usr/bin/env bash
# Sets up, builds and runs the whole test suite: every label (unit, dds, netns,
# interop, python, docker) in the release tree; then, in the sanitized tree
# (scripts/build.sh --sanitize: clang, ASan + UBSan, libFuzzer), the labels
# unit and dds again and a short run of every fuzz target (label fuzz).
# XHMAP_TEST_SANITIZED=0 leaves the sanitized tree out.
# All DDS traffic stays on this machine: the tests use the localhost-only
# transport profile and a random domain id per run, and scripts/rtps_guard.py
# fails the run when an RTPS packet crosses any interface but the loopback.
#
# The sanitized tree compiles while the release tests run, at the idle
# scheduling class: the tests keep the CPU whenever they want it, and the
# compiler takes what they leave (most DDS tests wait more than they compute).
# The checks of the tree and the pure-Python unit tests run no compiled code
# and are left out of the sanitized tree.
#
# Extra arguments go to ctest in the release tree alone, e.g.
# scripts/test.sh -L unit.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${XHMAP_BUILD_DIR:-$root/build}"
sanitized="${XHMAP_SANITIZE_BUILD_DIR:-$root/build-sanitize}"
with_sanitized=0
if [ $# -eq 0 ] && [ "${XHMAP_TEST_SANITIZED:-1}" = "1" ]; then with_sanitized=1; fi

bash "$root/scripts/build.sh"
status=0

# The sanitized build in the background. Its packages are installed first, in
# the foreground: apt takes a lock that the docker test's set-up also needs.
sanitize_pid=""
sanitize_log=""
stop_sanitized_build() {
  [ -n "$sanitize_pid" ] || return 0
  kill -TERM -- "-$sanitize_pid" 2>/dev/null || true
  wait "$sanitize_pid" 2>/dev/null || true
  sanitize_pid=""
}
if [ "$with_sanitized" = 1 ]; then
  bash "$root/scripts/setup.sh"
  bash "$root/scripts/setup.sh" clang-14 libclang-rt-14-dev llvm-14
  sanitize_log="$(mktemp)"
  idle=(chrt --idle 0)
  "${idle[@]}" true 2>/dev/null || idle=(nice -n 19)
  echo "test.sh: building the sanitized tree $sanitized in the background (${idle[*]})"
  setsid "${idle[@]}" bash "$root/scripts/build.sh" --sanitize >"$sanitize_log" 2>&1 &
  sanitize_pid=$!
fi

# scripts/rtps_guard.py watches every interface but the loopback for DDS
# packets while the tests run; one seen fails the run.
guard_dir="$(mktemp -d)"
guard_pid=""
stop_guard() {
  [ -n "$guard_pid" ] || return 0
  kill -TERM "$guard_pid" 2>/dev/null || true
  local guard_status=0
  wait "$guard_pid" || guard_status=$?
  guard_pid=""
  if [ "$guard_status" = 1 ]; then
    echo "test.sh: DDS traffic left the loopback (see rtps_guard above)"
    status=1
  fi
}
trap 'stop_sanitized_build; stop_guard; rm -rf "$guard_dir"; [ -z "$sanitize_log" ] || rm -f "$sanitize_log"' EXIT
python3 "$root/scripts/rtps_guard.py" --ready "$guard_dir/ready" &
guard_pid=$!
while [ ! -e "$guard_dir/ready" ] && kill -0 "$guard_pid" 2>/dev/null; do sleep 0.1; done
[ -e "$guard_dir/ready" ] || { wait "$guard_pid" || true; guard_pid=""; }

(cd "$build" && ctest --output-on-failure --timeout 300 -j 2 "$@") || status=$?
if [ "$with_sanitized" != 1 ]; then
  stop_guard
  exit "$status"
fi

echo "test.sh: sanitized tree $sanitized"
build_status=0
wait "$sanitize_pid" || build_status=$?
sanitize_pid=""
if [ "$build_status" != 0 ]; then
  cat "$sanitize_log"
  echo "test.sh: the sanitized build failed (status $build_status)"
  stop_guard
  exit 1
fi
tail -n 3 "$sanitize_log"
(cd "$sanitized" && ctest --output-on-failure --timeout 300 -j 2 -L 'unit|dds') || status=$?
(cd "$sanitized" && ctest --output-on-failure -j 2 -L fuzz) || status=$?
stop_guard
exit "$status"
