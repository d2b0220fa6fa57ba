#!/usr/bin/env bash
# Fails if any C++ file differs from clang-format's output (.clang-format at the root).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
files=$(git ls-files '*.cpp' '*.hpp' 2>/dev/null || find . -name '*.cpp' -o -name '*.hpp' | grep -v '^./build')
if [ -z "$files" ]; then exit 0; fi
# shellcheck disable=SC2086
if ! clang-format --dry-run --Werror $files; then
  echo "formatting differs: run clang-format -i on the files above"
  exit 1
fi
echo "format check: clean"
