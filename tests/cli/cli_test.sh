#!/usr/bin/env bash
# The command line's contract (DESIGN §6): exit status 0 / 1 / 2, messages that name the
# key and range, a CSV with a header and one row per control step, byte-identical reruns.
set -u
peglab="$1"
out="$2"
mkdir -p "$out"
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

expect_status() {  # expected_status description command...
  local want="$1" what="$2"
  shift 2
  "$@" >"$out/stdout" 2>"$out/stderr"
  local got=$?
  [ "$got" = "$want" ] || fail "$what: exit $got, expected $want ($(cat "$out/stderr"))"
}
expect_text() {  # file pattern description
  grep -q -- "$2" "$1" || fail "$3: '$2' not in $(cat "$1")"
}

expect_status 0 "list" "$peglab" list
expect_text "$out/stdout" "box2d" "list shows box2d"
expect_text "$out/stdout" "peg_insertion" "list shows the peg task"
expect_text "$out/stdout" "reinforce" "list shows the learners"

expect_status 0 "pd rollout" "$peglab" rollout --task peg_insertion --backend box2d --out "$out/a.csv"
expect_text "$out/stdout" "success: false" "PD alone jams"
expect_text "$out/stdout" "final pose:" "prints the final pose"
expect_text "$out/stdout" "cost" "prints the cost"
head -n 1 "$out/a.csv" | grep -q '^step,time,x,y,theta,vx,vy,omega,fx,fy,torque' || fail "CSV header"
rows=$(($(wc -l <"$out/a.csv") - 1))
[ "$rows" = 300 ] || fail "CSV has $rows rows, expected 300"

expect_status 0 "pd rollout again" "$peglab" rollout --task peg_insertion --backend box2d --out "$out/b.csv"
cmp -s "$out/a.csv" "$out/b.csv" || fail "two identical rollouts wrote different CSV"

# every built backend: the same rollout twice gives byte-identical CSV, also after contacts
for backend in $("$peglab" list | awk '/^backends:/{on=1;next} /^[a-z]/{on=0} on && !/not built/{print $1}'); do
  expect_status 0 "pd rollout on $backend" "$peglab" rollout --backend "$backend" --out "$out/$backend.1.csv"
  expect_status 0 "pd rollout on $backend again" "$peglab" rollout --backend "$backend" --out "$out/$backend.2.csv"
  cmp -s "$out/$backend.1.csv" "$out/$backend.2.csv" || fail "$backend: two identical rollouts wrote different CSV"
  awk -F, 'NR > 1 && $12 > 0 {found = 1} END {exit !found}' "$out/$backend.1.csv" ||
    fail "$backend: the PD rollout saw no contact (the determinism check must cover contacts)"
  # the example task plugin (tasks/push_box, docs/plugins.md "Adding a task") runs on every engine
  expect_status 0 "push_box on $backend" "$peglab" rollout --task push_box --backend "$backend"
  expect_text "$out/stdout" "success: true" "$backend: PD pushes the box to its goal"
  expect_status 0 "push_box far on $backend" "$peglab" rollout --task push_box --backend "$backend" --set task.mass=8
  expect_text "$out/stdout" "success: false" "$backend: a heavy box is still on its way at the horizon"
done

# check-task on every built-in task (the example plugin's in plugin_test.sh)
for task in $("$peglab" list | awk '/^tasks:/{on=1;next} /^[a-z]/{on=0} on {print $1}'); do
  expect_status 0 "check-task $task" "$peglab" check-task "$task"
  expect_text "$out/stdout" "check-task: ok" "$task passes check-task"
done

# robustness: the learned-like forcing under lateral impulses before the slot, every engine;
# a rerun gives the same table; pushes that large make it fail more often
robust=(robustness "$(dirname "$0")/../../experiments/seed_dmp.toml" --theta 0.137,-0.204
  --set 'disturbance.magnitudes=[0, 4]' --set 'disturbance.direction="lateral"'
  --set 'disturbance.window=[0.05, 0.5]' --set disturbance.samples=6)
expect_status 0 "robustness" "$peglab" "${robust[@]}" --out "$out/robust.csv"
expect_text "$out/stdout" "50% success" "robustness gives the 50%-success magnitude"
head -n 1 "$out/robust.csv" | grep -q '^backend,magnitude,samples,successes,diverged,wilson_low,wilson_high$' || fail "robustness CSV header"
awk -F, 'NR > 1 && $2 == 0 && $4 != 6 {bad = 1} END {exit bad}' "$out/robust.csv" || fail "undisturbed episodes did not all succeed: $(cat "$out/robust.csv")"
awk -F, 'NR > 1 && $2 == 4 && $4 == 6 {bad = 1} END {exit bad}' "$out/robust.csv" || fail "4 m/s lateral impulses never failed: $(cat "$out/robust.csv")"
expect_status 0 "robustness again" "$peglab" "${robust[@]}" --out "$out/robust2.csv"
cmp -s "$out/robust.csv" "$out/robust2.csv" || fail "robustness is not reproducible"

expect_status 0 "forced rollout" "$peglab" rollout --policy dmp --set policy.theta_y=1.5
expect_text "$out/stdout" "success: true" "the documented forcing inserts"
grep -q "resolved: false" "$out/stdout" && fail "the default step flagged the forcing unresolved"

# a physics step the task cannot resolve is refused; a coarse one it accepts is flagged
# where the peg moves further than the clearance in one step
expect_status 2 "1 s physics step" "$peglab" rollout --set task.control_period=1 --set task.substeps=1 --set task.horizon=20
expect_text "$out/stderr" "coarser than the 0.01 s the task can resolve" "a 1 s physics step is refused"
expect_status 0 "10 ms physics step" "$peglab" rollout --set task.substeps=2
expect_text "$out/stdout" "resolved: false" "the PD rollout at 10 ms is flagged unresolved"
expect_text "$out/stdout" "391% of the clearance" "the travel per step is given against the clearance"

expect_status 2 "unknown backend" "$peglab" rollout --task peg_insertion --backend nosuch
expect_text "$out/stderr" "known backends: box2d" "unknown backend lists the known ones"
expect_status 2 "unknown task" "$peglab" rollout --task nosuch
expect_text "$out/stderr" "known tasks: peg_insertion" "unknown task lists the known ones"
expect_status 2 "unknown key" "$peglab" rollout --set task.no_such_key=1
expect_text "$out/stderr" "no_such_key" "unknown key is named"
expect_status 2 "out of range" "$peglab" rollout --set task.slot_width=1000
expect_text "$out/stderr" "slot_width" "out-of-range key is named"
expect_text "$out/stderr" "\[0.1, 20\]" "out-of-range message gives the range"
expect_status 2 "not a number" "$peglab" rollout --set task.horizon=abc
expect_status 2 "unknown policy key" "$peglab" rollout --policy dmp --set policy.nope=1
expect_status 2 "bad usage" "$peglab" rollout --no-such-flag
expect_status 2 "no subcommand" "$peglab"
expect_status 0 "help" "$peglab" rollout --help
# an unwritable --out is bad input, found before the episode runs (issue 10)
expect_status 2 "unwritable output" "$peglab" rollout --out /nonexistent-dir/x.csv
expect_text "$out/stderr" "cannot write this file" "unwritable output is named"
grep -q "final pose" "$out/stdout" && fail "the episode ran before --out was checked"

expect_status 0 "compare" "$peglab" compare --task peg_insertion --backends box2d --out "$out/cmp.csv"
expect_text "$out/stdout" "max |dx|" "compare prints the difference columns"
head -n 1 "$out/cmp.csv" | grep -q '^backend,step,time,x' || fail "compare CSV header"
rows=$(grep -c '^box2d,' "$out/cmp.csv")
[ "$rows" = 300 ] || fail "compare CSV has $rows box2d rows, expected 300"
expect_status 2 "compare unknown backend" "$peglab" compare --backends box2d,nosuch
expect_text "$out/stderr" "unknown backend 'nosuch'" "compare names the unknown backend"
expect_status 2 "compare bad prefix" "$peglab" compare --backends box2d --set nosuch.key=1

# refine: the same episode over a ladder of physics steps on every engine
expect_status 0 "refine" "$peglab" refine --policy dmp --set policy.theta_y=1.5 --substeps 8,16,32 \
  --backends box2d --out "$out/refine.csv"
expect_text "$out/stdout" "box2d: converged" "refine prints each engine's verdict"
expect_text "$out/stdout" "<- converged" "refine marks the converged step"
head -n 1 "$out/refine.csv" | grep -q '^backend,substeps,dt,outcome,' || fail "refine CSV header"
rows=$(($(wc -l <"$out/refine.csv") - 1))
[ "$rows" = 3 ] || fail "refine CSV has $rows rows, expected 3 (one per step)"
expect_status 0 "refine perturbed" "$peglab" refine --policy dmp --set policy.theta_y=1.5 \
  --substeps 8,16 --backends box2d --perturb 1e-6 --samples 2
expect_text "$out/stdout" "perturbed (1e-06, 2 each)" "refine reports the perturbed reruns"
expect_status 2 "refine decreasing ladder" "$peglab" refine --substeps 8,4 --out "$out/never.csv"
expect_text "$out/stderr" "increase strictly" "refine says what is wrong with the ladder"
[ -e "$out/never.csv" ] && fail "a refused refine wrote its --out file"
expect_status 2 "refine samples without perturb" "$peglab" refine --samples 3
expect_status 2 "refine unknown backend" "$peglab" refine --backends nosuch
expect_text "$out/stderr" "unknown backend 'nosuch'" "refine names the unknown backend"
expect_status 2 "refine unwritable out" "$peglab" refine --substeps 1,2 --backends box2d \
  --out /nonexistent-dir/x.csv
expect_status 0 "refine help" "$peglab" refine --help
# the issue's case (docs/physics-step.md): at the finest step every engine ends the same
# way, within 0.05 m of the others
expect_status 0 "refine the edge case" "$peglab" refine --policy dmp --set policy.theta_y=0.1151 \
  --set policy.theta_theta=-0.1921 --out "$out/edge.csv"
awk -F, 'NR > 1 && $2 == 256 {n++; o[n] = $4; x[n] = $6; y[n] = $7}
  END {
    if (n < 2) exit 1
    for (i = 2; i <= n; i++) {
      if (o[i] != o[1]) exit 1
      d = sqrt((x[i] - x[1])^2 + (y[i] - y[1])^2); if (d > 0.05) exit 1
    }
  }' "$out/edge.csv" || fail "at 256 substeps the engines differ in outcome or by > 0.05 m: $(grep ',256,' "$out/edge.csv")"

# learning: the seed's DMP problem with PI2 learns; 1 and 2 threads give identical records
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
expect_status 0 "learn pi2 1 thread" "$peglab" learn "$here/experiments/seed_dmp.toml" --learner pi2 \
  --backend box2d --seed 1 --jobs 1 --out "$out/learn1"
expect_text "$out/stdout" "task learned after" "PI2 learns the seed's DMP problem"
expect_status 0 "learn pi2 2 threads" "$peglab" learn "$here/experiments/seed_dmp.toml" --learner pi2 \
  --backend box2d --seed 1 --jobs 2 --out "$out/learn2"
cmp -s "$out/learn1/learn.csv" "$out/learn2/learn.csv" || fail "--jobs 1 and --jobs 2 records differ"
head -n 1 "$out/learn1/learn.csv" | grep -q '^iteration,rollouts,batch_mean_cost' || fail "learn CSV header"
printf '[experiment]\ntask = "peg_insertion"\nlerner = "pi2"\n' >"$out/bad.toml"
expect_status 2 "learn unknown key" "$peglab" learn "$out/bad.toml"
expect_text "$out/stderr" "bad.toml:3: unknown key 'lerner'" "learn names file, line and key"
printf '[task]\nslot_width = 99.0\n' >"$out/range.toml"
expect_status 2 "learn out of range" "$peglab" learn "$out/range.toml"
expect_text "$out/stderr" "range.toml:2: " "learn names the line of a bad value"
expect_status 2 "learn unknown learner" "$peglab" learn "$here/experiments/seed_dmp.toml" --learner nosuch
expect_text "$out/stderr" "known learners: cem, cmaes, fd, pi2, pibb, reinforce" "unknown learner lists the known ones"

expect_status 2 "learn pi2 on the linear policy" "$peglab" learn "$here/experiments/seed_linear.toml" --learner pi2
policy_line=$(grep -n '^policy = ' "$here/experiments/seed_linear.toml" | cut -d: -f1)
expect_text "$out/stderr" "seed_linear.toml:$policy_line: learner 'pi2' needs parameter-space" \
  "PI2 needs the DMP, said before any run"

# --set: a key as if the file said it; a bad one names the override
expect_status 0 "learn --set" "$peglab" learn "$here/experiments/seed_dmp.toml" --learner fd \
  --set experiment.max_iterations=2 --set learner.fd.max_step=0 --out "$out/learn_set"
expect_text "$out/stdout" "not learned within 2 iterations" "--set reaches [experiment]"
expect_status 2 "learn --set unknown key" "$peglab" learn "$here/experiments/seed_dmp.toml" \
  --set learner.pi2.hh=3
expect_text "$out/stderr" "--set learner.pi2.hh=3: unknown key 'hh'" "--set names the override and key"

# every shipped experiment and suite file passes its own checks (--check runs nothing)
experiments="$(cd "$(dirname "${BASH_SOURCE[0]}")/../../experiments" && pwd)"
for f in "$experiments"/*.toml; do
  if grep -q '^\[suite\]' "$f"; then
    expect_status 0 "suite --check $(basename "$f")" "$peglab" suite "$f" --check
  else
    expect_status 0 "learn --check $(basename "$f")" "$peglab" learn "$f" --check
  fi
  expect_text "$out/stdout" ": ok (" "--check of $(basename "$f") says ok"
done

# One --set grammar (issue 25): task.horizon=50 is the same key in every command
h=(--set task.horizon=50)
expect_status 0 "rollout task.horizon" "$peglab" rollout "${h[@]}"
expect_text "$out/stdout" "50 control steps" "rollout takes task.horizon"
expect_status 0 "compare task.horizon" "$peglab" compare --backends box2d,mujoco "${h[@]}"
expect_text "$out/stdout" "50 control steps" "compare takes task.horizon"
expect_status 0 "refine task.horizon" "$peglab" refine --backends box2d --substeps 8,16 "${h[@]}"
expect_text "$out/stdout" "50 control steps" "refine takes task.horizon"
expect_status 0 "check-task task.horizon" "$peglab" check-task peg_insertion --backends box2d "${h[@]}"
expect_text "$out/stdout" "50 control steps" "check-task takes task.horizon"
expect_status 0 "render task.horizon" "$peglab" render --backends box2d --out "$out/h.html" "${h[@]}"
expect_text "$out/h.html" '"steps":50' "render takes task.horizon"
# learn: a cost summed over 50 steps is below the one over the default 300
first_cost() { awk -F, 'NR == 2 { print $5 }' "$1/learn.csv"; }
expect_status 0 "learn task.horizon" "$peglab" learn "$here/experiments/seed_dmp.toml" \
  --set experiment.max_iterations=1 --out "$out/learn_h50" "${h[@]}"
expect_status 0 "learn default horizon" "$peglab" learn "$here/experiments/seed_dmp.toml" \
  --set experiment.max_iterations=1 --out "$out/learn_h300"
awk -v a="$(first_cost "$out/learn_h50")" -v b="$(first_cost "$out/learn_h300")" 'BEGIN { exit !(a + 0 < b + 0) }' ||
  fail "learn ignores task.horizon: theta_0 costs $(first_cost "$out/learn_h50") at 50 steps, $(first_cost "$out/learn_h300") at 300"
expect_status 2 "a bare --set key" "$peglab" rollout --set horizon=50
expect_text "$out/stderr" "task.horizon" "a bare key is refused with its prefixed spelling"

if [ "$failures" -ne 0 ]; then
  echo "$failures CLI contract check(s) failed"
  exit 1
fi
echo "CLI contract: all checks passed"
