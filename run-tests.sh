#!/usr/bin/env bash
# The README's test command: install what is missing, build with warnings as errors,
# run every test (unit, backend conformance on each engine, command line), and check
# the formatting.
#   ./run-tests.sh              Release build in build/
#   ./run-tests.sh --sanitize   the same tests built with AddressSanitizer and
#                               UndefinedBehaviorSanitizer, in build-sanitize/
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
"$here/scripts/install-deps.sh"
if [ "${1:-}" = "--sanitize" ]; then
  build_dir="${BUILD_DIR:-$here/build-sanitize}"
  # no benchmarks (they time code, and their allocation test replaces malloc)
  BUILD_DIR="$build_dir" "$here/scripts/build.sh" -DPEGLAB_WERROR=ON -DPEGLAB_SANITIZE=ON \
    -DPEGLAB_BUILD_BENCHMARKS=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo
  # every report fails the test that made it; leaks are reported at each process's exit
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:halt_on_error=1:strict_string_checks=1"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  ctest --test-dir "$build_dir" --output-on-failure -j 2
  exit 0
fi
"$here/scripts/build.sh" -DPEGLAB_WERROR=ON
ctest --test-dir "${BUILD_DIR:-$here/build}" --output-on-failure -j 2
"$here/scripts/check-format.sh"
# no function longer than 80 lines outside the declarative tables it lists
"$here/scripts/function_sizes.py" --max 80
# no #include from a lower library folder to a higher one, and no circle between folders
"$here/scripts/include_layers.py"
