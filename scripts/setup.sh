#!/usr/bin/env bash
# Installs the Debian 12 packages xhmap needs to build, test and run, and
# the pinned npm packages of the JavaScript test tools (tests/record, from
# its package-lock.json). With --build-only, only what building the programs
# needs (the container image's build stage); with package names as
# arguments, only those (scripts/compose.sh, scripts/build.sh). Idempotent;
# run as root (or with sudo available).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

BUILD_PACKAGES=(
  build-essential cmake ninja-build pkg-config git clang-format-14
  libfastrtps-dev libfastcdr-dev fastddsgen
  libopencv-core-dev libopencv-imgproc-dev libopencv-calib3d-dev
  libopencv-imgcodecs-dev libopencv-videoio-dev
  libeigen3-dev libyaml-cpp-dev libcli11-dev libzstd-dev liblz4-dev
  libssl-dev openssl libboost-dev
  python3
)
# The second DDS vendor, the network tools of the namespace tests, the
# browser of the live view's test, and Node with npm for the JavaScript test
# tools (Debian's, unless a node with npm is already there).
TEST_PACKAGES=(
  libgtest-dev libgmock-dev libbenchmark-dev
  cyclonedds-dev cyclonedds-tools fastdds-tools iproute2 chromium
)
if ! command -v npm >/dev/null 2>&1; then TEST_PACKAGES+=(nodejs npm); fi

npm_tools=1
if [ "${1:-}" = "--build-only" ]; then
  PACKAGES=("${BUILD_PACKAGES[@]}")
  npm_tools=0
elif [ $# -gt 0 ]; then
  PACKAGES=("$@")
  npm_tools=0
else
  PACKAGES=("${BUILD_PACKAGES[@]}" "${TEST_PACKAGES[@]}")
fi

# The exact versions of tests/record/package-lock.json, again only when the
# lock file changed since the last install.
install_npm_tools() {
  local dir="$root/tests/record"
  if [ "$npm_tools" -eq 0 ]; then return 0; fi
  if [ -f "$dir/node_modules/.package-lock.json" ] &&
     [ "$dir/node_modules/.package-lock.json" -nt "$dir/package-lock.json" ]; then
    echo "setup: npm packages of tests/record present"
    return 0
  fi
  echo "setup: installing the npm packages of tests/record"
  (cd "$dir" && npm ci --no-audit --no-fund --ignore-scripts)
}

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ "${#missing[@]}" -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages present"
  install_npm_tools
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
install_npm_tools
