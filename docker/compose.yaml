# The three services, each in its own container of one image: the camera on
# the synthetic scene (config/scenes/demo.yaml), the tilt service simulated,
# and the obstacle service. Host networking and host IPC keep DDS on this
# machine's loopback and shared memory (ROS_AUTOMATIC_DISCOVERY_RANGE
# LOCALHOST unless set otherwise: the localhost transport profile), so a
# subscriber on the host with the same ROS_DOMAIN_ID receives the grid, e.g.
# build/clients/grid_viewer/xhmap-grid-viewer. SUBNET reaches the network as
# a stock ROS 2 node does.
#
# scripts/compose.sh up|test|down runs this file; by hand, from the
# repository root:  docker-compose -f docker/compose.yaml up --build
# ROS_DOMAIN_ID selects the domain (default 42). XHMAP_BUILD_CONTEXT, when
# set, is the source tree to build from (default: the repository).
# XHMAP_BASE_IMAGE names the Debian 12 base image (default debian:bookworm).
# XHMAP_CAMERA_MEDIA=1 builds the camera's file and video sources into the
# image too (see docker/Dockerfile; devices and files must then be mapped in).
#
# The services run as XHMAP_UID:XHMAP_GID (default 1000:1000, the image's
# user), never as root: Fast DDS shared memory made by one uid is not
# usable by another, so a host subscriber gets data over shared memory only
# when it runs as the same uid (a root container and a non-root host user
# see each other in discovery and then deliver nothing). Set both to the
# host user's, e.g. XHMAP_UID=$(id -u) XHMAP_GID=$(id -g).
# Each container's health is its service's diagnostics (the image's
# HEALTHCHECK, bin/xhmap-health); a service that exits is restarted unless
# the deployment was stopped.
# UDP receive buffers: with host networking net.core.rmem_max is the host's
# (the engine refuses net.* sysctls here); set it on the host (README, DDS
# settings).
x-service: &service
  image: xhmap:latest
  network_mode: host
  ipc: host
  user: "${XHMAP_UID:-1000}:${XHMAP_GID:-1000}"
  restart: unless-stopped
  environment:
    ROS_DOMAIN_ID: "${ROS_DOMAIN_ID:-42}"
    ROS_AUTOMATIC_DISCOVERY_RANGE: "${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}"
  # The services stop cleanly on SIGTERM (no shared-memory files left).
  stop_signal: SIGTERM
  stop_grace_period: 10s
services:
  tilt:
    <<: *service
    build:
      context: "${XHMAP_BUILD_CONTEXT:-..}"
      dockerfile: docker/Dockerfile
      args:
        BASE_IMAGE: "${XHMAP_BASE_IMAGE:-debian:bookworm}"
        XHMAP_CAMERA_MEDIA: "${XHMAP_CAMERA_MEDIA:-0}"
    command: ["bin/xhmap-tilt", "--config", "config/tilt.yaml"]
  obstacles:
    <<: *service
    command: ["bin/xhmap-obstacles", "--config", "config/obstacle.yaml"]
    depends_on: [tilt]
  camera:
    <<: *service
    command: ["bin/xhmap-camera", "--config", "config/camera.yaml"]
    depends_on: [obstacles]
