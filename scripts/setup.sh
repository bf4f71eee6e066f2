#!/usr/bin/env bash
# Installs the Debian 12 packages xhmap needs to build, test and run, or
# the packages named as arguments instead (scripts/compose.sh does that).
# Idempotent; run as root (or with sudo available).
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config git clang-format-14
  libfastrtps-dev libfastcdr-dev fastddsgen
  libopencv-core-dev libopencv-imgproc-dev libopencv-calib3d-dev
  libopencv-imgcodecs-dev libopencv-videoio-dev
  libeigen3-dev libyaml-cpp-dev libcli11-dev libzstd-dev liblz4-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  cyclonedds-dev cyclonedds-tools fastdds-tools iproute2
  python3
)
if [ $# -gt 0 ]; then PACKAGES=("$@"); fi

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ "${#missing[@]}" -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
