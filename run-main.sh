#!/usr/bin/env bash
# The README's main command: install what is missing, build, and run the main job.
# Until `peglab suite` exists (issue 5) the main job is the cross-engine calibration and
# one learning run per engine:
#   1. the PD controller alone on every built engine (it jams at the slot mouth),
#   2. the documented DMP forcing theta_y = 1.5 on every engine (it inserts),
#   3. PI2 learning the seed's 2-parameter DMP problem on every engine (seed 1).
# Results (CSV) go to results/ (or $OUT_DIR).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
"$here/scripts/install-deps.sh"
"$here/scripts/build.sh"
peglab="${BUILD_DIR:-$here/build}/experiments/peglab"
out="${OUT_DIR:-$here/results}"
mkdir -p "$out"

"$peglab" list
echo
echo "== 1. PD alone (all forcing weights 0), every engine"
"$peglab" compare --task peg_insertion --policy pd --out "$out/compare_pd.csv"
echo
echo "== 2. DMP with the documented forcing theta_y = 1.5, every engine"
"$peglab" compare --task peg_insertion --policy dmp --set policy.theta_y=1.5 \
  --out "$out/compare_forced.csv"
for backend in $("$peglab" list | awk '/^backends:/{on=1;next} /^[a-z]/{on=0} on && !/not built/{print $1}'); do
  echo
  echo "== 3. PI2 on the seed's DMP problem, $backend"
  "$peglab" learn "$here/experiments/seed_dmp.toml" --learner pi2 --backend "$backend" \
    --seed 1 --jobs 2 --out "$out/learn_pi2_$backend"
done
echo
echo "results written to $out"
