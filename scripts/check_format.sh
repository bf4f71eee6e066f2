#!/usr/bin/env bash
# Checks that every C and C++ source of the project is formatted as
# .clang-format says (clang-format 14, --dry-run -Werror): prints each file
# that is not, with the lines clang-format would change, and exits 1.
# Fix with: scripts/check_format.sh --fix
# Generated code (idl/ output lives in the build tree) and fuzz corpora are
# not sources and are not checked.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
format="$(command -v clang-format-14 || command -v clang-format || true)"
if [ -z "$format" ]; then
  echo "check_format: clang-format not found (scripts/setup.sh installs it)" >&2
  exit 2
fi
if [ -d .git ] || git rev-parse --git-dir >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files '*.c' '*.h' '*.cpp' '*.hpp' | grep -v '^tests/fuzz/corpus/')
else
  mapfile -t files < <(find services clients tests benchmarks -name '*.[ch]' -o -name '*.[ch]pp' |
                       grep -v '^tests/fuzz/corpus/' | sort)
fi
if [ "${1:-}" = "--fix" ]; then
  "$format" -i "${files[@]}"
  exit 0
fi
# One clang-format process checks every file (a process per file costs ~0.1 s
# each, most of a minute for the tree); only when that fails is each file
# checked on its own to name the ones that need formatting.
bad=()
if ! "$format" --dry-run -Werror "${files[@]}" >/dev/null 2>&1; then
  for f in "${files[@]}"; do
    "$format" --dry-run -Werror "$f" >/dev/null 2>&1 || bad+=("$f")
  done
  [ "${#bad[@]}" -gt 0 ] || { echo "check_format: $format failed on the tree" >&2; exit 2; }
fi
if [ "${#bad[@]}" -gt 0 ]; then
  for f in "${bad[@]}"; do
    echo "check_format: $f is not formatted:"
    "$format" "$f" | diff -u "$f" - | sed -n '3,40p' || true
  done
  echo "check_format: ${#bad[@]} of ${#files[@]} files need clang-format (scripts/check_format.sh --fix)" >&2
  exit 1
fi
echo "check_format: ${#files[@]} files formatted"
