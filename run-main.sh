#!/usr/bin/env bash
# The README's main command: install what is missing, build, and run the default
# cross-engine experiment: the seed report reproduced on every built engine
# (experiments/seed_reproduction_quick.toml), with its tables, figures and report in
# results/seed_reproduction_quick/report.md.
#   ./run-main.sh          the quick preset (3 seeds, reduced budgets)
#   ./run-main.sh --full   the full suite (experiments/seed_reproduction.toml, 10 seeds),
#                          into results/seed_reproduction/
# Further arguments go to `peglab suite` (e.g. --resume, --jobs 1); OUT_DIR=... sets the
# results folder.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
suite="$here/experiments/seed_reproduction_quick.toml"
out="${OUT_DIR:-$here/results/seed_reproduction_quick}"
if [ "${1:-}" = "--full" ]; then
  suite="$here/experiments/seed_reproduction.toml"
  out="${OUT_DIR:-$here/results/seed_reproduction}"
  shift
fi
"$here/scripts/install-deps.sh"
"$here/scripts/build.sh"
peglab="${BUILD_DIR:-$here/build}/cli/peglab"
"$peglab" list
echo
if [ -e "$out/results.sqlite" ] && [[ " $* " != *" --resume "* ]]; then
  # never overwrite finished results: keep the old folder under a dated name
  mv "$out" "$out.$(date +%Y%m%d-%H%M%S)"
fi
"$peglab" suite "$suite" --out "$out" "$@"
echo
echo "report: $out/report.md"
