# The three services on the synthetic scene, each in its own container.
# Host networking and IPC keep DDS on this machine's loopback and shared
# memory (the localhost transport profile), as everywhere in the project.
# Watch the grid from the host: build/clients/grid_viewer/xhmap-grid-viewer
# with the same ROS_DOMAIN_ID.
version: "3.3"
x-service: &service
  image: xhmap:latest
  network_mode: host
  ipc: host
  environment:
    ROS_DOMAIN_ID: "${ROS_DOMAIN_ID:-42}"
    ROS_LOCALHOST_ONLY: "1"
  stop_signal: SIGTERM
services:
  tilt:
    <<: *service
    build: {context: .., dockerfile: docker/Dockerfile}
    command: ["build/services/tilt/xhmap-tilt", "--config", "config/tilt.yaml"]
  obstacles:
    <<: *service
    command: ["build/services/obstacle/xhmap-obstacles", "--config", "config/obstacle.yaml"]
    depends_on: [tilt]
  camera:
    <<: *service
    command: ["build/services/camera/xhmap-camera", "--config", "config/camera.yaml"]
    depends_on: [obstacles]
