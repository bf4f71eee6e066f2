# The three services, each in its own container of one image: the camera on
# the synthetic scene (config/scenes/demo.yaml), the tilt service simulated,
# and the obstacle service. Host networking and host IPC keep DDS on this
# machine's loopback and shared memory (ROS_LOCALHOST_ONLY=1: the localhost
# transport profile), so a subscriber on the host with the same ROS_DOMAIN_ID
# receives the grid, e.g. build/clients/grid_viewer/xhmap-grid-viewer.
#
# scripts/compose.sh up|test|down runs this file; by hand, from the
# repository root:  docker-compose -f docker/compose.yaml up --build
# ROS_DOMAIN_ID selects the domain (default 42). XHMAP_BUILD_CONTEXT, when
# set, is the source tree to build from (default: the repository).
# XHMAP_BASE_IMAGE names the Debian 12 base image (default debian:bookworm).
# XHMAP_CAMERA_MEDIA=1 builds the camera's file and video sources into the
# image too (see docker/Dockerfile; devices and files must then be mapped in).
version: "3.4"
x-service: &service
  image: xhmap:latest
  network_mode: host
  ipc: host
  environment:
    ROS_DOMAIN_ID: "${ROS_DOMAIN_ID:-42}"
    ROS_LOCALHOST_ONLY: "1"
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
