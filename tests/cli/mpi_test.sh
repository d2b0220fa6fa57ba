#!/usr/bin/env bash
# Suites over MPI (issue 13): the mini suite run in one process, with
# `mpirun --oversubscribe -n 3` (a coordinator and 2 workers) and as 3 shards merged gives
# byte-identical CSVs; a worker killed mid-suite, then --resume under MPI, ends identical
# too; errors come once, from rank 0, with exit 2.
# Usage: mpi_test.sh PEGLAB SOURCE_DIR OUT MPIEXEC EXTRA_PLUGIN
#   (MPIEXEC empty: MPI configured out; EXTRA_PLUGIN: tests/plugins' flawed_box)
set -u
peglab="$1"
src="$2"
out="$3"
mpiexec="${4:-}"
extra_plugin="${5:-}"
if [ -z "$mpiexec" ]; then
  echo "SKIPPED: peglab was configured without MPI (apt-get install libopenmpi-dev openmpi-bin, then reconfigure)"
  exit 77
fi
# shellcheck source=suite_checks.sh
source "$src/tests/cli/suite_checks.sh"
mini_suite_scratch "$src" "$out"
launcher=("$mpiexec" --oversubscribe)
[ "$(id -u)" = 0 ] && launcher+=(--allow-run-as-root)  # CI runs as root
no_python=(--python /bin/false)

run 0 whole.log "$peglab" suite mini_suite.toml --out whole --jobs 1 "${no_python[@]}"
run 0 mpi.log "${launcher[@]}" -n 3 "$peglab" suite mini_suite.toml --out mpi "${no_python[@]}"
grep -q "2 worker processes (MPI)" mpi.log || fail "mpirun -n 3 did not run 2 workers: $(head -3 mpi.log)"
grep -q "coordinator: 40 units committed" mpi.log || fail "the coordinator did not report its units"
# both workers ran units, and rank 0 wrote the only store
grep -q ", rank 1" mpi.log || fail "rank 1 ran no unit"
grep -q ", rank 2" mpi.log || fail "rank 2 ran no unit"
same_csvs whole mpi "one process vs mpirun -n 3"
[ -s mpi/report.md ] || fail "no report under MPI"
[ "$(sqlite3 mpi/results.sqlite "SELECT count(*) FROM runs WHERE unit_id IS NULL OR seconds IS NULL")" = 0 ] ||
  fail "a run without its unit id or duration"
# the unit ids are where-independent: the same in both stores
[ "$(sqlite3 whole/results.sqlite "SELECT group_concat(key || unit_id, ',') FROM (SELECT * FROM runs ORDER BY key)")" = \
  "$(sqlite3 mpi/results.sqlite "SELECT group_concat(key || unit_id, ',') FROM (SELECT * FROM runs ORDER BY key)")" ] ||
  fail "unit ids differ between one process and MPI"
for k in 1 2 3; do
  run 0 "shard$k.log" "$peglab" suite mini_suite.toml --shard "$k/3" --out "s$k" --jobs 1 "${no_python[@]}"
done
run 0 merge.log "$peglab" merge merged s1 s2 s3 "${no_python[@]}"
same_csvs whole merged "one process vs 3 shards merged"

# a worker killed mid-suite (SIGKILL after its 3rd unit, its result never sent): the
# launcher ends the job, every committed run is kept, and --resume under MPI finishes
PEGLAB_TEST_WORKER_DIE_AFTER=3 run 137 die.log "${launcher[@]}" -x PEGLAB_TEST_WORKER_DIE_AFTER -n 3 \
  "$peglab" suite mini_suite.toml --out killed "${no_python[@]}"
kept=$(sqlite3 killed/results.sqlite "SELECT count(*) FROM runs")
{ [ "$kept" -ge 2 ] && [ "$kept" -lt 40 ]; } || fail "after a worker died, $kept runs were kept (expected some, not all)"
run 0 resume.log "${launcher[@]}" -n 3 "$peglab" suite mini_suite.toml --out killed --resume "${no_python[@]}"
grep -q "$kept already finished" resume.log || fail "resume did not keep the $kept finished runs: $(head -1 resume.log)"
same_csvs whole killed "killed worker, then --resume"

# errors: a bad suite file is refused by rank 0 alone (exit 2, the message once)
sed 's/^seeds = \[1, 2\]/seeds = [1, 1]/' mini_suite.toml >bad_suite.toml
run 2 bad.log "${launcher[@]}" -n 3 "$peglab" suite bad_suite.toml --out bad "${no_python[@]}"
[ "$(grep -c "lists 1 twice" bad.log)" = 1 ] || fail "a bad suite under MPI: $(cat bad.log)"
[ -e bad/results.sqlite ] && fail "a refused suite made a store"
# a worker started on other inputs (MPMD: rank 1 reads another suite file) is refused
sed 's/^seeds = \[1, 2\]/seeds = [1, 3]/' mini_suite.toml >other_suite.toml
run 2 other.log "${launcher[@]}" -n 1 "$peglab" suite mini_suite.toml --out other "${no_python[@]}" : \
  -n 1 "$peglab" suite other_suite.toml --out other "${no_python[@]}"
grep -q "rank 1 on .* has other inputs than rank 0" other.log || fail "a worker with other inputs: $(cat other.log)"
[ -e other/results.sqlite ] && fail "a store was made with a mismatched worker"
# a run that fails on a worker (flawed_box's declared cost turns negative: RunError) ends
# the suite with exit 1, naming the run and the rank
cat >flawed.toml <<'TOML'
[experiment]
task = "flawed_box"
policy = "dmp"
learner = "pi2"
max_iterations = 2
[policy]
learned_dofs = ["x"]
[task]
mistake = 6
TOML
printf '[suite]\nbackends = ["box2d"]\nseeds = [1, 2]\n[learning.flawed]\nexperiment = "flawed.toml"\nlearners = ["pi2"]\n' >flawed_suite.toml
run 1 flawed.log "${launcher[@]}" -n 3 "$peglab" --plugin "$extra_plugin" suite flawed_suite.toml --out flawed "${no_python[@]}"
grep -q "peglab: failed: the task's state cost at step 50 is -1.*(run learn/flawed/box2d/pi2/[12] on rank [12] on " flawed.log ||
  fail "a unit failing on a worker: $(cat flawed.log)"
# only suites run over MPI
run 2 learn.log "${launcher[@]}" -n 2 "$peglab" learn mini_dmp.toml --out learn_out
[ "$(grep -c "only \`peglab suite\` runs over MPI" learn.log)" = 1 ] || fail "learn under MPI: $(cat learn.log)"

if [ "$failures" -gt 0 ]; then
  echo "$failures failure(s)"
  exit 1
fi
echo "MPI tests passed"
