#!/usr/bin/env bash
# The README's main command: install what is missing, build, and run the main job.
# For now the main job is the calibration of DESIGN §3 on every built engine: the PD
# controller alone jams at the slot mouth, the documented forcing inserts.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
"$here/scripts/install-deps.sh"
"$here/scripts/build.sh"
peglab="${BUILD_DIR:-$here/build}/experiments/peglab"
out="${OUT_DIR:-$here/results}"
mkdir -p "$out"
"$peglab" list
for backend in $("$peglab" list | awk '/^backends:/{on=1;next} /^[a-z]/{on=0} on && !/not built/{print $1}'); do
  echo
  echo "== $backend: PD alone (all forcing weights 0)"
  "$peglab" rollout --task peg_insertion --backend "$backend" --policy pd --out "$out/pd_$backend.csv"
  echo
  echo "== $backend: DMP with the documented forcing theta_y = 1.5"
  "$peglab" rollout --task peg_insertion --backend "$backend" --policy dmp \
    --set policy.theta_y=1.5 --out "$out/forced_$backend.csv"
done
echo
echo "trajectories written to $out"
