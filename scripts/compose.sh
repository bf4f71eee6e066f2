#!/usr/bin/env bash
# Builds the xhmap image and runs the docker-compose deployment of the three
# services (docker/compose.yaml: camera on the synthetic scene, tilt
# simulated, obstacles; host network and IPC, localhost-only DDS).
#
#   scripts/compose.sh up     build, then run in the foreground; Ctrl-C stops
#                             and removes the containers
#   scripts/compose.sh test [--probe FILE] [--collect S]
#                             build, start detached on a random domain, check
#                             from this host that the grids mark the scene's
#                             obstacles, stop, check that nothing is left
#                             (--probe: the xhmap_service_probe to use, default
#                             the build folder's, built when missing;
#                             --collect: seconds of grids after the first, 10)
#   scripts/compose.sh down   stop and remove the deployment's containers
#
# Uses a working Docker engine when there is one. Otherwise it installs
# Debian's podman, runc, docker-compose (1.29) and debootstrap when missing
# and drives podman's Docker-compatible API on a socket in a temporary
# folder. The Debian 12 base image is made with debootstrap from the
# mirror apt already uses when the engine does not have it
# (localhost/xhmap-base:bookworm). Run as root (or with sudo).
#
# Environment: ROS_DOMAIN_ID (up; compose's default otherwise),
# XHMAP_COMPOSE_PROJECT (compose project name, default xhmap),
# XHMAP_BUILD_DIR (host build folder for the probe, default build),
# XHMAP_BUILD_CONTEXT (a source tree to build the image from instead of a
# copy of this one), XHMAP_CAMERA_MEDIA (see docker/compose.yaml).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

usage() {
  sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d' | sed 's/^# \{0,1\}//' >&2
  exit 2
}

[ $# -ge 1 ] || usage
command="$1"
shift
probe=""
collect_s=10
case "$command" in
  up | down) [ $# -eq 0 ] || usage ;;
  test)
    while [ $# -gt 0 ]; do
      case "$1" in
        --probe) [ $# -ge 2 ] || usage; probe="$(realpath -m "$2")"; shift 2 ;;
        --collect) [ $# -ge 2 ] || usage; collect_s="$2"; shift 2 ;;
        *) usage ;;
      esac
    done
    ;;
  *) usage ;;
esac
cd "$root"

project="${XHMAP_COMPOSE_PROJECT:-xhmap}"
image="xhmap:latest"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

work="$(mktemp -d "${TMPDIR:-/tmp}/xhmap-compose.XXXXXX")"
service_pid=""
cleanup() {
  if [ -n "$service_pid" ]; then
    kill -TERM "$service_pid" 2>/dev/null || true
    wait "$service_pid" 2>/dev/null || true
  fi
  $SUDO rm -rf "$work"
}
trap cleanup EXIT

log() { echo "compose: $*"; }
now_s() { date +%s.%N; }
elapsed() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.1f", b - a }'; }

# --- engine -----------------------------------------------------------------

apt_install() { bash "$root/scripts/setup.sh" "$@"; }

engine=""
compose_cmd=()
if command -v docker >/dev/null 2>&1 && docker info >/dev/null 2>&1; then
  engine="docker"
  if command -v docker-compose >/dev/null 2>&1; then
    compose_cmd=(docker-compose)
  elif docker compose version >/dev/null 2>&1; then
    compose_cmd=(docker compose)
  else
    apt_install docker-compose
    compose_cmd=(docker-compose)
  fi
  log "using the Docker engine"
else
  if [ "$(id -u)" -ne 0 ]; then
    log "no working Docker engine; podman is used as root here: run with sudo" >&2
    exit 1
  fi
  # runc is named so that it satisfies podman's 'crun | runc': runc is the
  # runtime configured below. debootstrap makes the base image.
  apt_install podman runc docker-compose debootstrap
  engine="podman"
  compose_cmd=(docker-compose)
  # Only this script's podman reads this file: container rlimits no higher than
  # a sandboxed host allows, and runc.
  cat >"$work/containers.conf" <<'EOF'
[containers]
default_ulimits = ["nofile=1024:1024", "nproc=1024:1024"]
[engine]
runtime = "runc"
EOF
  export CONTAINERS_CONF="$work/containers.conf"
  # Its own session: Ctrl-C in the terminal must not stop the API while
  # docker-compose is still stopping the containers through it.
  setsid podman system service --time=0 "unix://$work/podman.sock" \
    >"$work/podman-service.log" 2>&1 &
  service_pid=$!
  for _ in $(seq 100); do
    [ -S "$work/podman.sock" ] && break
    kill -0 "$service_pid" 2>/dev/null || break
    sleep 0.1
  done
  if [ ! -S "$work/podman.sock" ]; then
    cat "$work/podman-service.log" >&2
    log "the podman API service did not start" >&2
    exit 1
  fi
  export DOCKER_HOST="unix://$work/podman.sock"
  # docker-compose builds through the API itself, not through a docker CLI
  # that may or may not be installed.
  export COMPOSE_DOCKER_CLI_BUILD=0
  log "using podman's Docker API on $DOCKER_HOST"
fi

compose() { "${compose_cmd[@]}" -f "$root/docker/compose.yaml" -p "$project" "$@"; }

# Containers of this compose project, running or not.
project_containers() {
  $engine ps -a -q --filter "label=com.docker.compose.project=$project"
}

# --- images -----------------------------------------------------------------

# A local name that no engine tries to pull: podman's Docker API would take
# 'debian:bookworm' for an image of a remote registry.
base_image="localhost/xhmap-base:bookworm"
export XHMAP_BASE_IMAGE="$base_image"

has_image() { $engine image inspect "$1" >/dev/null 2>&1; }

# Makes the Debian 12 base image from Debian's packages, from the mirror apt
# already uses on this machine.
make_base_image() {
  apt_install debootstrap
  local mirror=""
  if compgen -G "/etc/apt/sources.list.d/*.sources" >/dev/null; then
    mirror="$(grep -hm1 '^URIs:' /etc/apt/sources.list.d/*.sources | awk '{print $2}' | head -n1)"
  fi
  if [ -z "$mirror" ] && [ -f /etc/apt/sources.list ]; then
    mirror="$(awk '/^deb /{print $2; exit}' /etc/apt/sources.list)"
  fi
  if [ -z "$mirror" ]; then
    log "no Debian mirror found in apt's sources" >&2
    exit 1
  fi
  log "making $base_image with debootstrap from $mirror"
  local t0
  t0="$(now_s)"
  $SUDO debootstrap --variant=minbase bookworm "$work/rootfs" "$mirror" >"$work/debootstrap.log" 2>&1 || {
    tail -n 30 "$work/debootstrap.log" >&2
    exit 1
  }
  $SUDO rm -rf "$work/rootfs/var/cache/apt/archives/"*.deb "$work/rootfs/var/lib/apt/lists/"*
  log "debootstrap took $(elapsed "$t0" "$(now_s)") s"
  t0="$(now_s)"
  $SUDO tar -C "$work/rootfs" -c . | $engine import - "$base_image" >"$work/import.log" 2>&1 || {
    cat "$work/import.log" >&2
    exit 1
  }
  $SUDO rm -rf "$work/rootfs"
  log "import took $(elapsed "$t0" "$(now_s)") s"
}

# The build context: the source tree without build folders or anything else
# git ignores, so no build output is sent to the engine.
stage_context() {
  if [ -n "${XHMAP_BUILD_CONTEXT:-}" ]; then
    log "building from $XHMAP_BUILD_CONTEXT"
    return
  fi
  local context="$work/context"
  mkdir -p "$context"
  if git -C "$root" rev-parse --is-inside-work-tree >/dev/null 2>&1; then
    git -C "$root" ls-files -z --cached --others --exclude-standard |
      while IFS= read -r -d '' f; do [ -e "$f" ] && printf '%s\0' "$f"; done |
      tar --null -T - -cf - | tar -C "$context" -xf -
  else
    tar --exclude=./.git --exclude='./build*' --exclude=./out -cf - . | tar -C "$context" -xf -
  fi
  export XHMAP_BUILD_CONTEXT="$context"
}

build_image() {
  has_image "$base_image" || make_base_image
  stage_context
  log "building $image"
  local t0
  t0="$(now_s)"
  compose build
  log "image build took $(elapsed "$t0" "$(now_s)") s"
  local size
  size="$($engine image inspect "$image" --format '{{.Size}}')"
  log "image $image: $(awk -v s="$size" 'BEGIN { printf "%.0f MB", s / 1e6 }')"
}

# --- subcommands --------------------------------------------------------------

do_down() {
  compose down --remove-orphans
  local left
  left="$(project_containers)"
  if [ -n "$left" ]; then
    log "containers of project $project still present: $left" >&2
    return 1
  fi
  log "no containers of project $project left"
}

do_up() {
  build_image
  log "ROS_DOMAIN_ID=${ROS_DOMAIN_ID:-(unset: the default of docker/compose.yaml)}; Ctrl-C stops"
  log "watch from the host: ${XHMAP_BUILD_DIR:-build}/clients/grid_viewer/xhmap-grid-viewer with that ROS_DOMAIN_ID"
  # Ctrl-C reaches docker-compose, which stops the containers; then remove them.
  local status=0 interrupted=0
  trap 'interrupted=1' INT
  compose up --abort-on-container-exit || status=$?
  trap - INT
  [ "$interrupted" -eq 1 ] && status=0
  do_down || status=1
  return "$status"
}

# Fast DDS shared-memory port files of one domain (its ports are
# 7400 + 250 * domain + 0..249); a participant that stops cleanly removes its
# own.
domain_shm_files() {
  local lo=$((7400 + 250 * $1))
  find /dev/shm -maxdepth 1 -name 'fastrtps_port*' -printf '%f\n' 2>/dev/null |
    awk -v lo="$lo" -v hi="$((lo + 249))" '
      match($0, /^fastrtps_port[0-9]+/) { p = substr($0, 14, RLENGTH - 13) + 0;
                                          if (p >= lo && p <= hi) print }' || true
}

do_test() {
  local build_dir="${XHMAP_BUILD_DIR:-$root/build}"
  if [ -z "$probe" ]; then
    probe="$build_dir/tests/services/xhmap_service_probe"
    if [ ! -x "$probe" ]; then
      bash "$root/scripts/setup.sh"
      cmake -S "$root" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release
      cmake --build "$build_dir" --target xhmap_service_probe
    fi
  fi
  [ -x "$probe" ] || { log "no probe at $probe" >&2; return 1; }
  local checker="$root/tests/docker/check_grids.py"

  build_image
  if [ -n "$(project_containers)" ]; then
    log "project $project already has containers; run scripts/compose.sh down first" >&2
    return 1
  fi

  local domain=$(((RANDOM % 190) + 1))
  [ "$domain" -eq 42 ] && domain=191  # compose's default: a running deployment may use it
  if [ -n "$(domain_shm_files "$domain")" ]; then
    domain=$(((domain % 190) + 1))  # another run is on it right now
  fi
  local probe_log="$work/probe.log" status=0
  log "test on domain $domain"

  local probe_args
  read -r -a probe_args <<<"$(python3 "$checker" --probe-args)"
  FASTRTPS_DEFAULT_PROFILES_FILE="$root/qos_profiles/xhmap_profiles.xml" ROS_LOCALHOST_ONLY=1 \
    "$probe" --domain "$domain" --duration 900 "${probe_args[@]}" >"$probe_log" 2>&1 &
  local probe_pid=$!
  for _ in $(seq 100); do
    grep -q '^READY' "$probe_log" && break
    sleep 0.1
  done

  local t_up t_first=""
  t_up="$(now_s)"
  ROS_DOMAIN_ID="$domain" compose up -d || status=1
  if [ "$status" -eq 0 ]; then
    for _ in $(seq 1800); do
      if grep -q '^GRID' "$probe_log"; then
        t_first="$(now_s)"
        break
      fi
      sleep 0.1
    done
  fi
  if [ -n "$t_first" ]; then
    log "first grid $(elapsed "$t_up" "$t_first") s after 'up -d'; collecting for ${collect_s} s"
    sleep "$collect_s"
  else
    log "no grid within 180 s of 'up -d'" >&2
    status=1
  fi
  kill -TERM "$probe_pid" 2>/dev/null || true
  local probe_status=0
  wait "$probe_pid" || probe_status=$?
  compose logs --no-color >"$work/services.log" 2>&1 || true

  # Stop first, to read how each service ended, then remove.
  local t_stop ids
  t_stop="$(now_s)"
  compose stop || status=1
  log "stop took $(elapsed "$t_stop" "$(now_s)") s"
  ids="$(project_containers)"
  if [ -n "$ids" ]; then
    # shellcheck disable=SC2086
    while read -r name code; do
      if [ "$code" = 0 ]; then
        log "PASS $name exited with status 0 on SIGTERM"
      else
        log "FAIL $name exited with status $code on SIGTERM"
        status=1
      fi
    done < <($engine inspect --format '{{.Name}} {{.State.ExitCode}}' $ids)
  fi
  do_down || status=1

  python3 "$checker" "$probe_log" || status=1
  if [ "$probe_status" -ne 0 ]; then
    log "FAIL the probe exited with status $probe_status"
    status=1
  fi
  local leftovers
  leftovers="$(domain_shm_files "$domain")"
  if [ -n "$leftovers" ]; then
    log "FAIL shared-memory files of domain $domain left: $(echo "$leftovers" | tr '\n' ' ')"
    status=1
  else
    log "PASS no shared-memory files of domain $domain left"
  fi
  if [ "$status" -ne 0 ]; then
    echo "--- probe (last 40 lines)"
    tail -n 40 "$probe_log"
    echo "--- services (last 60 lines)"
    tail -n 60 "$work/services.log"
  fi
  log "$([ "$status" -eq 0 ] && echo PASS || echo FAIL)"
  return "$status"
}

case "$command" in
  up) do_up ;;
  test) do_test ;;
  down) do_down ;;
esac
