#!/usr/bin/env bash
# Prints, one a line, the Debian packages that hold the shared libraries the
# given programs load (ldd, then dpkg -S): what a runtime image must install.
set -euo pipefail
for program in "$@"; do
  ldd "$program" | awk '/=> \// { print $3 }'
done | sort -u | while read -r lib; do
  # Debian 12 registers some libraries under /lib and others under /usr/lib.
  for path in "$lib" "$(readlink -f "$lib")" "${lib#/usr}" "/usr${lib#/usr}"; do
    if owner="$(dpkg -S "$path" 2>/dev/null)"; then
      echo "${owner%%:*}"
      continue 2
    fi
  done
  echo "runtime_packages: no package holds $lib" >&2
  exit 1
done | sort -u
