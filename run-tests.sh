#!/usr/bin/env bash
# The README's test command: install what is missing, build with warnings as errors,
# run every test (unit, backend conformance on each engine, command line), and check
# the formatting.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
"$here/scripts/install-deps.sh"
"$here/scripts/build.sh" -DPEGLAB_WERROR=ON
ctest --test-dir "${BUILD_DIR:-$here/build}" --output-on-failure -j 2
"$here/scripts/check-format.sh"
