#!/usr/bin/env bash
# `peglab suite`'s contract: a finished suite has its store, CSVs and report; a suite
# killed with SIGKILL half-way and resumed ends with every run once and the same results
# as an uninterrupted one; results do not depend on --jobs; bad input exits 2 before any
# run; finished results are never overwritten.
set -u
peglab="$1"
out="$2"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
suite="$here/mini_suite.toml"
rm -rf "$out"
mkdir -p "$out"
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# uninterrupted, 2 jobs, without figures (an interpreter without matplotlib)
"$peglab" suite "$suite" --out "$out/a" --jobs 2 --python /bin/false >"$out/a.log" 2>&1 ||
  fail "suite a exited $? ($(tail -3 "$out/a.log"))"
[ -f "$out/a/report.md" ] || fail "no report.md"
grep -q "## Learning: dmp" "$out/a/report.md" || fail "report has no learning table"
grep -q "## Claims, checked" "$out/a/report.md" || fail "report has no claims"
grep -q "## Appendix: the input files" "$out/a/report.md" || fail "report has no appendix"
grep -q "Figures were not made" "$out/a/report.md" || fail "report does not say figures are missing"
grep -q "## Discretisation: what changes with the physics step" "$out/a/report.md" ||
  fail "report has no Discretisation part"
grep -q "### The value grid at both steps" "$out/a/report.md" || fail "report has no grid at both steps"
grep -q "rerun at the reference step" "$out/a/report.md" || fail "report has no learned policies rerun"
grep -q "## Robustness to pushes (the seed's section 6)" "$out/a/report.md" || fail "report has no robustness part"
# the rollout player of the learned insertions, linked from the report, one panel per engine
grep -qF "Player: [players/learned.html](players/learned.html)" "$out/a/report.md" || fail "report does not link the player"
[ -f "$out/a/players/learned.html" ] || fail "no players/learned.html"
grep -qF '"name":"box2d (' "$out/a/players/learned.html" || fail "the player has no box2d panel"
grep -q "^| box2d | dmp | " "$out/a/report.md" || fail "report has no robustness row for the DMP on box2d"
# every learned run of group dmp at both magnitudes, 3 episodes each
learned=$(sqlite3 "$out/a/results.sqlite" "SELECT COUNT(*) FROM learning_runs WHERE grp = 'dmp' AND learned = 1")
pushed=$(sqlite3 "$out/a/results.sqlite" "SELECT COUNT(*) FROM robustness WHERE samples = 3")
[ "$pushed" = "$((2 * learned))" ] || fail "robustness rows: $pushed, expected 2 per learned run ($learned)"
# [stability]: the same learned policies under execution noise, in their own table
noised=$(sqlite3 "$out/a/results.sqlite" "SELECT COUNT(*) FROM stability WHERE samples = 2")
[ "$noised" = "$((2 * learned))" ] || fail "stability rows: $noised, expected 2 per learned run ($learned)"
grep -q "## Stability under execution noise (the seed's section 6)" "$out/a/report.md" ||
  fail "report has no stability part"
grep -q '"the learned policies are very unstable"\*\* — \(agrees\|does not agree\|inconclusive\)' \
  "$out/a/report.md" || fail "report has no stability verdict"
# [sensitivity]: group dmp's runs again from 2 initial thetas (2 learners x 2 seeds); the
# first theta is the experiment's own, and the streams are the learning run's, so there
# the sensitivity runs are the learning runs
grep -q "## Sensitivity to the initial parameters (the seed's section 6)" "$out/a/report.md" ||
  fail "report has no sensitivity part"
grep -q '"the methods are very sensitive to the initial parameters"\*\* — \(agrees\|does not agree\|inconclusive\)' \
  "$out/a/report.md" || fail "report has no sensitivity verdict"
[ "$(sqlite3 "$out/a/results.sqlite" "SELECT COUNT(*) FROM sensitivity")" = 8 ] || fail "sensitivity rows: expected 8"
[ "$(sqlite3 "$out/a/results.sqlite" "SELECT COUNT(*) FROM sensitivity s JOIN learning_runs l ON
  l.grp = s.grp AND l.backend = s.backend AND l.learner = s.learner AND l.seed = s.seed WHERE
  s.point = 0 AND s.theta0 = '0.6;0' AND s.learned = l.learned AND s.iterations = l.iterations AND
  s.final_noise_free_cost = l.final_noise_free_cost")" = 4 ] ||
  fail "from the experiment's own initial theta the sensitivity runs differ from the learning runs"
# [dimensions]: group dmp's REINFORCE runs with p = 1, 2 bases, learning (y, theta) and
# (x, y, theta): 2 x 2 cells x its own seeds [2]; the cell (1, y+theta) is the group's own
# problem with the learning run's streams, so there the run is the learning run
grep -q "## Higher-dimensional policies (the seed's section 6)" "$out/a/report.md" ||
  fail "report has no higher-dimension part"
grep -q '"the methods could not learn higher-dimensional parameters"\*\* — \(agrees\|does not agree\|inconclusive\)' \
  "$out/a/report.md" || fail "report has no higher-dimension verdict"
[ "$(sqlite3 "$out/a/results.sqlite" "SELECT COUNT(*) FROM dimensions WHERE seed = 2")" = 4 ] ||
  fail "dimensions rows: expected 4, all of seed 2 ([dimensions] seeds)"
[ "$(sqlite3 "$out/a/results.sqlite" "SELECT COUNT(*) FROM dimensions")" = 4 ] || fail "dimensions rows: expected 4"
[ "$(sqlite3 "$out/a/results.sqlite" "SELECT group_concat(DISTINCT bases || '/' || dofs || '/' || parameters) FROM
  (SELECT * FROM dimensions ORDER BY bases, length(dofs))")" = "1/y+theta/2,1/x+y+theta/3,2/y+theta/4,2/x+y+theta/6" ] ||
  fail "dimensions cells or their parameter counts are not (1, y+theta, 2) (1, x+y+theta, 3) (2, y+theta, 4) (2, x+y+theta, 6)"
[ "$(sqlite3 "$out/a/results.sqlite" "SELECT COUNT(*) FROM dimensions d JOIN learning_runs l ON
  l.grp = d.grp AND l.backend = d.backend AND l.learner = d.learner AND l.seed = d.seed WHERE
  d.bases = 1 AND d.dofs = 'y+theta' AND d.learned = l.learned AND d.iterations = l.iterations AND
  d.final_noise_free_cost = l.final_noise_free_cost")" = 1 ] ||
  fail "at the group's own bases and DOFs the dimensions runs differ from the learning runs"
[ "$(sqlite3 "$out/a/results.sqlite" "SELECT COUNT(DISTINCT final_noise_free_cost) FROM dimensions")" -gt 1 ] ||
  fail "every dimensions cell ended at one cost: the cells do not change the problem"
# [dimensions] max_iterations = 3 against the group's 4: the plan's bound scales with it
plan_cost() { "$peglab" suite "$suite" --plan 2>/dev/null | awk -F, -v k="$1" '$1 == k { print $4 }'; }
[ "$(plan_cost dimensions/dmp/1/y+theta/box2d/reinforce/2)" = \
  "$(( $(plan_cost learn/dmp/box2d/reinforce/2) * 3 / 4 ))" ] ||
  fail "the [dimensions] budget (3 of the group's 4 iterations) does not reach its runs"
for f in learning_iterations learning_runs landscape arrows transfer filmstrip geometry refinement \
  refinement_pairs probes robustness stability sensitivity dimensions; do
  [ -s "$out/a/csv/$f.csv" ] || fail "csv/$f.csv missing or empty"
done
grep -q "## Learning: dmp_changed" "$out/a/report.md" || fail "report has no table for the second group"
grep -q "^dmp_changed,box2d,dmp,reinforce," "$out/a/csv/learning_iterations.csv" ||
  fail "learning_iterations.csv has no rows of group dmp_changed"
grep -q "(with \`learner.reinforce.learning_rate=2e-7\`)" "$out/a/report.md" ||
  fail "report does not say what the group's sets changed"
# diverged rollouts are flagged, not folded in: every arrow's batch is accounted for
# (used + excluded = its rollouts), iterations and filmstrip frames carry their flag
awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next }
  { if ($c["used"] + $c["excluded"] != $c["rollouts"]) bad = 1; rows++ }
  END { exit bad || !rows || !c["used"] }' "$out/a/csv/arrows.csv" ||
  fail "arrows.csv: used + excluded differ from rollouts (or no such columns)"
head -n 1 "$out/a/csv/learning_iterations.csv" | grep -q ",excluded$" ||
  fail "learning_iterations.csv has no excluded column"
head -n 1 "$out/a/csv/filmstrip.csv" | grep -q ",diverged$" || fail "filmstrip.csv has no diverged column"
total=$(sqlite3 "$out/a/results.sqlite" "SELECT COUNT(*) FROM runs" 2>/dev/null || echo "?")

# the same with 1 job: identical exports
"$peglab" suite "$suite" --out "$out/b" --jobs 1 --python /bin/false >"$out/b.log" 2>&1 ||
  fail "suite b exited $?"
for f in "$out"/a/csv/*.csv; do
  cmp -s "$f" "$out/b/csv/$(basename "$f")" || fail "--jobs 1 and 2 differ in $(basename "$f")"
done

# killed with SIGKILL after 5 commits, then resumed: identical exports, every run once
PEGLAB_TEST_KILL_AFTER=5 "$peglab" suite "$suite" --out "$out/c" --jobs 2 --python /bin/false \
  >"$out/c1.log" 2>&1
status=$?
[ "$status" = 137 ] || fail "the killed suite exited $status, expected 137 (SIGKILL)"
[ -f "$out/c/report.md" ] && fail "a killed suite wrote a report"
"$peglab" suite "$suite" --out "$out/c" --jobs 2 --python /bin/false >"$out/c2.log" 2>&1
status=$?
[ "$status" = 2 ] || fail "rerun without --resume exited $status, expected 2"
"$peglab" suite "$suite" --out "$out/c" --jobs 2 --resume --python /bin/false >"$out/c3.log" 2>&1 ||
  fail "resume exited $? ($(tail -3 "$out/c3.log"))"
grep -q "already finished" "$out/c3.log" || fail "resume did not report finished runs"
for f in "$out"/a/csv/*.csv; do
  cmp -s "$f" "$out/c/csv/$(basename "$f")" || fail "killed+resumed differs in $(basename "$f")"
done
if command -v sqlite3 >/dev/null; then
  resumed=$(sqlite3 "$out/c/results.sqlite" "SELECT COUNT(*), COUNT(DISTINCT key) FROM runs")
  [ "$resumed" = "$total|$total" ] || fail "after resume runs are '$resumed', expected $total once each"
fi

# bad input: exit 2 naming file and line, before any run
printf '[suite]\nbackends = ["box2d"]\nseedz = [1]\n' >"$out/bad.toml"
"$peglab" suite "$out/bad.toml" --out "$out/d" >"$out/d.log" 2>&1
status=$?
[ "$status" = 2 ] || fail "bad key exited $status, expected 2"
grep -q "bad.toml:3: unknown key 'seedz'" "$out/d.log" || fail "bad key message: $(cat "$out/d.log")"
[ -e "$out/d/results.sqlite" ] && fail "a bad suite file created a store"
printf '[suite]\nbackends = ["box2d"]\n[learning.x]\nexperiment = "%s"\nsets = ["learner.pi2.hh=1"]\n' \
  "$here/mini_dmp.toml" >"$out/bad3.toml"
"$peglab" suite "$out/bad3.toml" --out "$out/g" >"$out/g.log" 2>&1
[ $? = 2 ] || fail "a bad sets entry did not exit 2"
grep -q "bad3.toml:5: learning.x.sets 'learner.pi2.hh=1': unknown key 'hh'" "$out/g.log" ||
  fail "bad sets message: $(cat "$out/g.log")"
printf '[suite]\nbackends = ["nosuch"]\n' >"$out/bad2.toml"
"$peglab" suite "$out/bad2.toml" --out "$out/e" >"$out/e.log" 2>&1
[ $? = 2 ] || fail "unknown backend did not exit 2"
grep -q "bad2.toml:2: unknown backend 'nosuch'" "$out/e.log" || fail "unknown backend message: $(cat "$out/e.log")"

# --resume refuses a changed input, naming it: the experiment file a group uses
cp "$suite" "$out/resume_suite.toml"
cp "$here/mini_dmp.toml" "$out/mini_dmp.toml"
"$peglab" suite "$out/resume_suite.toml" --out "$out/h" --jobs 2 --python /bin/false >"$out/h1.log" 2>&1 ||
  fail "suite for the resume check exited $?"
sed -i 's/^max_iterations = 4/max_iterations = 5/' "$out/mini_dmp.toml"
"$peglab" suite "$out/resume_suite.toml" --out "$out/h" --resume --python /bin/false >"$out/h2.log" 2>&1
[ $? = 2 ] || fail "--resume after an experiment file changed did not exit 2"
grep -q "mini_dmp.toml' (named by \[learning.dmp\]) changed since the results" "$out/h2.log" ||
  fail "changed-input message: $(cat "$out/h2.log")"
# ... but a comment is not an input
cp "$here/mini_dmp.toml" "$out/mini_dmp.toml"
printf '# a comment does not change what runs\n' >>"$out/mini_dmp.toml"
"$peglab" suite "$out/resume_suite.toml" --out "$out/h" --resume --python /bin/false >"$out/h3.log" 2>&1 ||
  fail "--resume after a comment was added exited $? ($(tail -2 "$out/h3.log"))"

# one writer per results folder: a second suite on a folder in use exits 2 at once
"$peglab" suite "$suite" --out "$out/k" --jobs 1 --python /bin/false >"$out/k1.log" 2>&1 &
first=$!
for _ in $(seq 1 100); do [ -s "$out/k/.peglab.lock" ] && break; sleep 0.05; done
"$peglab" suite "$suite" --out "$out/k" --resume --python /bin/false >"$out/k2.log" 2>&1
[ $? = 2 ] || fail "a second suite on a folder in use did not exit 2"
grep -q "is in use by another peglab (pid $first" "$out/k2.log" || fail "lock message: $(cat "$out/k2.log")"
wait "$first" || fail "the first suite exited $? while a second was refused"

# --out that is a file: exit 2 before anything runs
: >"$out/a_file"
"$peglab" suite "$suite" --out "$out/a_file" >"$out/m.log" 2>&1
[ $? = 2 ] || fail "--out naming a file did not exit 2"
grep -q "exists and is not a folder" "$out/m.log" || fail "--out file message: $(cat "$out/m.log")"

# with figures, when matplotlib is there
if /usr/bin/python3 -c 'import matplotlib' 2>/dev/null; then
  "$peglab" suite "$suite" --out "$out/f" --jobs 2 >"$out/f.log" 2>&1 || fail "suite f exited $?"
  for fig in fig1_filmstrip arrows_fd arrows_pi2 fig5_dmp fig5_dmp_changed refinement \
    transfer transfer_reference robustness stability sensitivity dimensions; do
    [ -s "$out/f/figures/$fig.png" ] || fail "figures/$fig.png missing"
  done
  # every figure that is drawn is shown: each PNG of figures/ is linked from the report
  for png in "$out"/f/figures/*.png; do
    grep -qF "(figures/$(basename "$png"))" "$out/f/report.md" ||
      fail "report does not show $(basename "$png")"
  done
  # no shell: a folder named with quotes, spaces, a ';' command and non-ASCII letters works
  # end to end and runs nothing it names
  odd="$out/inj';touch INJECTED;' it's a tést"
  (cd "$out" && "$peglab" suite "$suite" --out "$odd" --jobs 2 >"$out/n.log" 2>&1) ||
    fail "suite with an odd --out exited $? ($(tail -3 "$out/n.log"))"
  [ -e "$out/INJECTED" ] && fail "a quote in --out ran a shell command"
  [ -s "$odd/figures/fig5_dmp.png" ] || fail "no figures under an odd --out: $(tail -3 "$out/n.log")"
fi

# [tuning]: pi2's exploration chosen from two values on tuning seed 7, then learned with it
# on the suite's seeds; the reported runs carry the chosen value and the report shows the
# protocol (and suite a's report, which checks claims, opens with its findings table)
cat >"$out/tuning.toml" <<EOF
[suite]
backends = ["box2d"]
seeds = [1, 2]
[learning.dmp]
experiment = "$here/mini_dmp.toml"
learners = ["pi2"]
[tuning]
seeds = [7]
[tuning.pi2]
set = "policy.variance"
values = [0.001, 0.01]
EOF
"$peglab" suite "$out/tuning.toml" --out "$out/t" --jobs 2 --python /bin/false >"$out/t.log" 2>&1 ||
  fail "tuning suite exited $? ($(tail -3 "$out/t.log"))"
[ "$(sqlite3 "$out/t/results.sqlite" "SELECT COUNT(*) FROM tuning_runs WHERE phase = 'tune'")" = 2 ] ||
  fail "tuning: expected 2 tuning runs (2 values x 1 tuning seed)"
chosen=$(awk -F, '$9 == 1 {print $5}' "$out/t/csv/tuning_choices.csv")
[ -n "$chosen" ] || fail "tuning: tuning_choices.csv marks no chosen value"
[ "$(sqlite3 "$out/t/results.sqlite" "SELECT group_concat(DISTINCT value) || '/' || COUNT(*) FROM tuning_runs WHERE phase = 'report'")" = "$chosen/2" ] ||
  fail "tuning: the reported runs (2 seeds) are not all of the chosen value $chosen"
grep -q "## Tuning: each learner's setting chosen on tuning seeds" "$out/t/report.md" ||
  fail "tuning: the report has no tuning part"
[ "$(grep -m1 '^## ' "$out/a/report.md")" = "## Findings" ] ||
  fail "the report does not open with its findings table"

# SIGTERM in the middle of a long learning unit (one batch of 10 000 rollouts: half a minute or more)
# stops the suite within a rollout, keeps the finished units and says how to resume; the
# bound checked here (10 s) is generous for a machine shared with other jobs
cat >"$out/long.toml" <<EOF
[suite]
backends = ["box2d"]
seeds = [1]
[learning.dmp]
experiment = "$here/mini_dmp.toml"
learners = ["pi2"]
sets = ["learner.pi2.batch_size=10000", "policy.theta_y=0.0"]
EOF
"$peglab" suite "$out/long.toml" --out "$out/long" --jobs 1 --python /bin/false >"$out/long.log" 2>&1 &
pid=$!
# the plan line is printed once the signal handlers are in place (a slow start, e.g. under
# the sanitizers, must not meet the default SIGTERM action); then into the batch
for _ in $(seq 600); do
  grep -q "units, 0 already finished" "$out/long.log" 2>/dev/null && break
  sleep 0.1
done
sleep 2
start=$(date +%s%N)
kill -TERM "$pid"
wait "$pid"
status=$?
elapsed_ms=$((($(date +%s%N) - start) / 1000000))
[ "$status" = 1 ] || fail "a suite stopped by SIGTERM exited $status, expected 1 ($(tail -3 "$out/long.log"))"
[ "$elapsed_ms" -lt 5000 ] || fail "a suite took $elapsed_ms ms to stop after SIGTERM"
grep -q "interrupted: .*rerun with --resume" "$out/long.log" ||
  fail "a stopped suite does not say how to resume: $(tail -3 "$out/long.log")"
echo "SIGTERM to exit in the middle of a 10000-rollout batch: $elapsed_ms ms"

if [ "$failures" -ne 0 ]; then
  echo "$failures suite check(s) failed"
  exit 1
fi
echo "suite contract: all checks passed"
