#!/usr/bin/env bash
# Fails (exit 1) when a tracked C++ file differs from .clang-format, naming each such file and
# its first differing line; prints nothing and exits 0 when every file is formatted.
# Fix with: git ls-files '*.cpp' '*.hpp' | xargs clang-format -i
set -euo pipefail
cd "$(dirname "$0")/.."
command -v clang-format >/dev/null || { echo "check-format.sh: clang-format not found (Debian package clang-format)" >&2; exit 1; }
mapfile -t files < <(git ls-files '*.cpp' '*.hpp' '*.h')
bad=0
for f in "${files[@]}"; do
  if ! out=$(clang-format --dry-run --Werror "$f" 2>&1); then
    echo "$(printf '%s\n' "$out" | grep -m1 -o "^$f:[0-9]*:[0-9]*"): not formatted as .clang-format says (clang-format -i $f)" >&2
    bad=1
  fi
done
exit "$bad"
