#!/usr/bin/env bash
# Installs the dependencies (scripts/setup.sh), then configures and builds
# xhmap into ${XHMAP_BUILD_DIR:-build}.
#
# scripts/build.sh --sanitize [TARGET...] builds the sanitized tree instead,
# into ${XHMAP_SANITIZE_BUILD_DIR:-build-sanitize}: clang 14 with AddressSanitizer
# and UndefinedBehaviorSanitizer on every target (-DXHMAP_SANITIZE=address,undefined)
# and the libFuzzer targets (-DXHMAP_FUZZ=ON), without the benchmarks and
# the docker test; TARGETs limit the build to those targets.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

if [ "${1:-}" = "--sanitize" ]; then
  shift
  build="${XHMAP_SANITIZE_BUILD_DIR:-$root/build-sanitize}"
  bash "$root/scripts/setup.sh"
  # The compiler, its sanitizer and libFuzzer runtimes, and llvm-symbolizer
  # for readable reports.
  bash "$root/scripts/setup.sh" clang-14 libclang-rt-14-dev llvm-14
  # Line tables are all the reports need (function, file, line) and build
  # far faster than full debug information.
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
    -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O2 -gline-tables-only -DNDEBUG" \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -gline-tables-only -DNDEBUG" \
    -DXHMAP_SANITIZE=address,undefined -DXHMAP_FUZZ=ON \
    -DXHMAP_BUILD_BENCHMARKS=OFF -DXHMAP_TEST_DOCKER=OFF
  targets=()
  for t in "$@"; do targets+=(--target "$t"); done
  cmake --build "$build" -j "$(nproc)" "${targets[@]}"
  exit 0
fi

build="${XHMAP_BUILD_DIR:-$root/build}"
bash "$root/scripts/setup.sh"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j "$(nproc)"
