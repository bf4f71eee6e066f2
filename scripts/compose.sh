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
#                             (tests/docker/compose_test.py, which runs each
#                             engine step through this script; --probe: the
#                             xhmap_service_probe to use, default the build
#                             folder's, built when missing; --collect:
#                             seconds of grids after the first, 10)
#   scripts/compose.sh down   stop and remove the deployment's containers
#   scripts/compose.sh build  build the image only
#   scripts/compose.sh status one line per container of the deployment,
#                             running or not: NAME STATE EXIT_CODE
#   scripts/compose.sh compose ARGS...
#                             docker-compose ARGS on docker/compose.yaml for
#                             this project, e.g. 'compose logs'
#   scripts/compose.sh docker ARGS...
#                             the docker command line ARGS against the same
#                             engine, e.g. 'docker exec xhmap_tilt_1 id -u'
#                             (podman's own when no docker CLI is installed)
#   scripts/compose.sh engine ARGS...
#                             the engine's own command line (docker or
#                             podman) ARGS: podman's Docker API leaves the
#                             HEALTHCHECK out of 'image inspect', its own
#                             CLI does not
#
# Uses a working Docker engine when there is one. Otherwise it installs
# Debian's podman, runc, docker-compose (1.29) and debootstrap when missing
# and drives podman's Docker-compatible API on a socket in a temporary
# folder while the subcommand runs (containers outlive it). The Debian 12
# base image is made with debootstrap from the mirror apt already uses when
# the engine does not have it (localhost/xhmap-base:bookworm). Run as root
# (or with sudo).
#
# Environment: ROS_DOMAIN_ID (up; compose's default otherwise),
# XHMAP_COMPOSE_PROJECT (compose project name, default xhmap),
# XHMAP_BUILD_DIR (host build folder for the probe, default build),
# XHMAP_BUILD_CONTEXT (a source tree to build the image from instead of a
# copy of this one), XHMAP_CAMERA_MEDIA, XHMAP_UID and XHMAP_GID (see
# docker/compose.yaml).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

usage() {
  sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d' | sed 's/^# \{0,1\}//' >&2
  exit 2
}

[ $# -ge 1 ] || usage
command="$1"
shift
case "$command" in
  up | down | build | status) [ $# -eq 0 ] || usage ;;
  compose | docker | engine) [ $# -ge 1 ] || usage ;;
  test)
    # The harness sits with the tests and needs no engine of its own.
    export PYTHONPATH="$root/tests/support${PYTHONPATH:+:$PYTHONPATH}"
    exec python3 "$root/tests/docker/compose_test.py" "$@"
    ;;
  *) usage ;;
esac
cd "$root"

project="${XHMAP_COMPOSE_PROJECT:-xhmap}"
image="xhmap:latest"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

log() { echo "compose: $*"; }
now_s() { date +%s.%N; }
elapsed() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.1f", b - a }'; }

# --- engine -----------------------------------------------------------------

apt_install() { bash "$root/scripts/setup.sh" "$@"; }

# This run's files, and podman's API service if this run started one: both
# go when the script ends, also on SIGTERM or Ctrl-C.
work=""
service_pid=""
cleanup() {
  if [ -n "$service_pid" ]; then
    kill -TERM "$service_pid" 2>/dev/null || true
    wait "$service_pid" 2>/dev/null || true
  fi
  if [ -n "$work" ]; then $SUDO rm -rf "$work"; fi
}
trap cleanup EXIT
trap 'exit 143' TERM
trap 'exit 130' INT

# Sets 'engine' and 'compose_cmd': the Docker engine, or podman behind a
# Docker API of this run. Says what it does on stderr: stdout is the
# subcommand's (status is read by the test).
engine=""
compose_cmd=()
setup_engine() {
  work="$(mktemp -d "${TMPDIR:-/tmp}/xhmap-compose.XXXXXX")"
  if command -v docker >/dev/null 2>&1 && docker info >/dev/null 2>&1; then
    engine="docker"
    if command -v docker-compose >/dev/null 2>&1; then
      compose_cmd=(docker-compose)
    elif docker compose version >/dev/null 2>&1; then
      compose_cmd=(docker compose)
    else
      apt_install docker-compose >&2
      compose_cmd=(docker-compose)
    fi
    log "using the Docker engine" >&2
    return
  fi
  if [ "$(id -u)" -ne 0 ]; then
    log "no working Docker engine; podman is used as root here: run with sudo" >&2
    exit 1
  fi
  # runc is named so that it satisfies podman's 'crun | runc': runc is the
  # runtime configured below. debootstrap makes the base image.
  apt_install podman runc docker-compose debootstrap >&2
  engine="podman"
  compose_cmd=(docker-compose)
  # Only this script's podman reads this file: container rlimits no higher than
  # a sandboxed host allows, and runc.
  printf '%s\n' '[containers]' 'default_ulimits = ["nofile=1024:1024", "nproc=1024:1024"]' \
    '[engine]' 'runtime = "runc"' >"$work/containers.conf"
  export CONTAINERS_CONF="$work/containers.conf"
  # Its own session: Ctrl-C in the terminal must not stop the API while
  # docker-compose is still stopping the containers through it. setsid
  # execs podman in the background child (no group leader), so $! is podman.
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
  log "using podman's Docker API on $DOCKER_HOST" >&2
}

# With XHMAP_KEYSTORE the services run secured (docker/compose.secure.yaml).
compose_files=(-f "$root/docker/compose.yaml")
if [ -n "${XHMAP_KEYSTORE:-}" ]; then
  XHMAP_KEYSTORE="$(realpath "$XHMAP_KEYSTORE")"
  export XHMAP_KEYSTORE
  compose_files+=(-f "$root/docker/compose.secure.yaml")
fi
compose() { "${compose_cmd[@]}" "${compose_files[@]}" -p "$project" "$@"; }

# The docker CLI talks to podman through DOCKER_HOST as to a Docker engine.
docker_cli() {
  if command -v docker >/dev/null 2>&1; then docker "$@"; else $engine "$@"; fi
}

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
  trap 'exit 130' INT
  [ "$interrupted" -eq 1 ] && status=0
  do_down || status=1
  return "$status"
}

# One line per container of the project, running or not: NAME STATE EXIT_CODE.
do_status() {
  local ids
  ids="$(project_containers)"
  [ -n "$ids" ] || return 0
  # shellcheck disable=SC2086
  $engine inspect --format '{{.Name}} {{.State.Status}} {{.State.ExitCode}}' $ids | sed 's|^/||'
}

setup_engine
case "$command" in
  up) do_up ;;
  down) do_down ;;
  build) build_image ;;
  status) do_status ;;
  compose) compose "$@" ;;
  docker) docker_cli "$@" ;;
  engine) $engine "$@" ;;
esac
