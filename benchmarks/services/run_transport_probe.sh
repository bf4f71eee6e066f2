#!/usr/bin/env bash
# Stage by stage cost of a 1.2 MB DisparityImage between two processes on
# this machine (localhost profile: shared memory and loopback UDP), each
# stage also as a multiple of a memcpy of the payload in the same process.
# usage: benchmarks/services/run_transport_probe.sh [BUILD_DIR [FRAMES [RATE_HZ [PROBE_OPTION...]]]]
# PROBE_OPTIONs (e.g. --shared) go to both the writer and the reader.
# FASTRTPS_DEFAULT_PROFILES_FILE, when set, picks the profiles file.
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$root/build}"
frames="${2:-300}"
rate="${3:-30}"
shift $(( $# < 3 ? $# : 3 ))
export FASTRTPS_DEFAULT_PROFILES_FILE="${FASTRTPS_DEFAULT_PROFILES_FILE:-$root/qos_profiles/xhmap_profiles.xml}"
probe="$build/benchmarks/services/xhmap_transport_probe"
reader=""
result="$(mktemp /tmp/xhmap_transport_XXXXXX)"
cleanup() {
  if [ -n "$reader" ]; then kill -TERM "$reader" 2>/dev/null; wait "$reader" 2>/dev/null; fi
  rm -f "$result"
}
trap cleanup EXIT
trap 'exit 1' INT TERM
domain="$(PYTHONPATH="$root/tests/support" python3 -m xhmap_testing.domains)"
"$probe" read --domain "$domain" --frames "$frames" --rate "$rate" "$@" > "$result" &
reader=$!
"$probe" write --domain "$domain" --frames "$frames" --rate "$rate" "$@" || exit 1
wait "$reader"
status=$?
reader=""
cat "$result"
exit "$status"
