# DDS Security for docker/compose.yaml: every service in its enclave
# (/xhmap/camera, /xhmap/tilt, /xhmap/obstacles) of the keystore folder
# XHMAP_KEYSTORE (absolute; made with scripts/security.sh demo DIR or
# `ros2 security create_keystore` and create_enclave), mounted read-only.
# ROS_SECURITY_STRATEGY is Enforce unless set: a service whose enclave files
# are missing or unreadable exits with status 2 naming the file. The
# containers' user (XHMAP_UID) must be able to read the keys (key.pem is
# mode 600 as security.sh writes it: make the keystore as that user).
#
# scripts/compose.sh adds this file when XHMAP_KEYSTORE is set; by hand:
#   docker-compose -f docker/compose.yaml -f docker/compose.secure.yaml up
x-secure: &secure
  environment:
    ROS_SECURITY_ENABLE: "true"
    ROS_SECURITY_STRATEGY: "${ROS_SECURITY_STRATEGY:-Enforce}"
    ROS_SECURITY_KEYSTORE: /keystore
  volumes:
    - "${XHMAP_KEYSTORE:?set XHMAP_KEYSTORE to the keystore folder}:/keystore:ro"
services:
  tilt: *secure
  obstacles: *secure
  camera: *secure
