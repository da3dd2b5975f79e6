#!/usr/bin/env bash
# Checks that every tracked C++ file (apps, bench, include, src, tests) is formatted with the
# repository's .clang-format: `clang-format --dry-run --Werror`. Prints the offending files and
# exits 1 if any is not; changes nothing. Fix with `clang-format -i <file>`.
# Usage: scripts/check-format.sh [files...]   (default: all tracked *.cpp / *.hpp)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
clang_format="${CLANG_FORMAT:-clang-format}"
if ! command -v "$clang_format" >/dev/null; then
  echo "check-format: $clang_format not found (Debian package clang-format)" >&2
  exit 2
fi
if (($#)); then
  files=("$@")
else
  mapfile -t files < <(git ls-files -- 'apps/*.cpp' 'apps/*.hpp' 'bench/*.cpp' 'bench/*.hpp' \
    'include/*.hpp' 'src/*.cpp' 'src/*.hpp' 'tests/*.cpp' 'tests/*.hpp' \
    'python/*.cpp' 'python/*.hpp' 'fuzz/*.cpp')
fi
bad=()
for f in "${files[@]}"; do
  if ! "$clang_format" --dry-run --Werror "$f" >/dev/null 2>&1; then bad+=("$f"); fi
done
if ((${#bad[@]})); then
  printf 'not formatted (clang-format -i): %s\n' "${bad[@]}" >&2
  echo "check-format: ${#bad[@]} of ${#files[@]} files not formatted" >&2
  exit 1
fi
echo "check-format: ${#files[@]} files formatted"
