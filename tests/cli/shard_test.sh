#!/usr/bin/env bash
# Shard and merge (issue 13): the mini suite run whole and as 3 shards merged gives
# byte-identical CSVs; merging again changes nothing; a shard of another suite, or one
# holding a different result for a run, is refused with exit 2 naming it.
# Usage: shard_test.sh PEGLAB SOURCE_DIR OUT
set -u
peglab="$1"
src="$2"
out="$3"
# shellcheck source=suite_checks.sh
source "$src/tests/cli/suite_checks.sh"
mini_suite_scratch "$src" "$out"

run 0 whole.log "$peglab" suite mini_suite.toml --out whole --jobs 2 --python /bin/false
for k in 1 2 3; do
  run 0 "shard$k.log" "$peglab" suite mini_suite.toml --shard "$k/3" --out "s$k" --jobs 1 --python /bin/false
  grep -q "shard $k/3 finished" "shard$k.log" || fail "shard $k/3 did not say it finished"
  [ -e "s$k/report.md" ] && fail "a shard wrote a report (only merge does)"
done
# the shares are disjoint and cover every independent run
total=$(sqlite3 whole/results.sqlite "SELECT count(*) FROM runs WHERE kind NOT IN ('transfer', 'filmstrip', 'probe', 'robustness', 'stability')")
shares=0
for k in 1 2 3; do shares=$((shares + $(sqlite3 "s$k/results.sqlite" "SELECT count(*) FROM runs"))); done
[ "$shares" = "$total" ] || fail "the shards hold $shares independent runs, the whole suite $total"
run 0 merge.log "$peglab" merge merged s1 s2 s3 --jobs 2 --python /bin/false
same_csvs whole merged "whole vs 3 shards merged"
[ -s merged/report.md ] || fail "merge wrote no report"

# idempotent: merging the same shards again into the same folder
run 0 merge_again.log "$peglab" merge merged s1 s2 s3 --python /bin/false
same_csvs whole merged "merged twice"
# shards merged in another order, and with a shard given twice refused
run 0 merge_order.log "$peglab" merge merged_order s3 s1 s2 --python /bin/false
same_csvs whole merged_order "shards in another order"
run 2 merge_twice.log "$peglab" merge merged_dup s1 s1
grep -q "shard 's1' is named twice" merge_twice.log || fail "a shard named twice: $(cat merge_twice.log)"

# a shard of another suite (other seeds) is refused, named
sed 's/^seeds = \[1, 2\]/seeds = [1, 3]/' mini_suite.toml >other_suite.toml
run 0 other.log "$peglab" suite other_suite.toml --shard 1/3 --out other --python /bin/false
run 2 merge_other.log "$peglab" merge merged_other s1 other
grep -q "shard 'other' is not a part of the same suite as 's1'" merge_other.log ||
  fail "another suite's shard: $(cat merge_other.log)"
[ -e merged_other/results.sqlite ] && fail "a refused merge created a store"

# two different results for one run: a copy of shard 1 with one result changed
cp -r s1 s1_changed
rm -f s1_changed/.peglab.lock
sqlite3 s1_changed/results.sqlite "UPDATE learning_runs SET final_noise_free_cost = final_noise_free_cost + 1 WHERE rowid = (SELECT min(rowid) FROM learning_runs)"
run 2 merge_conflict.log "$peglab" merge merged_conflict s1 s1_changed s2 s3
grep -q "two different results for one run: table learning_runs" merge_conflict.log ||
  fail "conflicting results: $(cat merge_conflict.log)"
# one run under two unit ids (its inputs were not the same): refused, naming the run
cp -r s1 s1_other_id
rm -f s1_other_id/.peglab.lock
sqlite3 s1_other_id/results.sqlite "UPDATE runs SET unit_id = 'f00' WHERE rowid = (SELECT min(rowid) FROM runs)"
run 2 merge_other_id.log "$peglab" merge merged_other_id s1 s1_other_id
grep -q "under two different unit ids" merge_other_id.log || fail "one run, two unit ids: $(cat merge_other_id.log)"
# every run carries its unit id, duration and expected cost
[ "$(sqlite3 merged/results.sqlite "SELECT count(*) FROM runs WHERE unit_id IS NULL OR seconds IS NULL OR expected_cost IS NULL")" = 0 ] ||
  fail "a merged run without its unit id, duration or expected cost"
# a shard cannot be resumed as another shard or as the whole suite
run 2 resume_other.log "$peglab" suite mini_suite.toml --shard 2/3 --out s1 --resume --python /bin/false
grep -q "are shard 1/3; this run is shard 2/3" resume_other.log || fail "resume as another shard: $(cat resume_other.log)"
run 2 bad_shard.log "$peglab" suite mini_suite.toml --shard 4/3 --out s4
grep -q "a shard is K/N with 1 <= K <= N" bad_shard.log || fail "--shard 4/3: $(cat bad_shard.log)"
# issue 28: merge --suite B of A's shards is refused before anything is written
run 2 merge_suite.log "$peglab" merge merged_suite s1 s2 s3 --suite other_suite.toml --python /bin/false
grep -q "the shards were made from another suite file than --suite 'other_suite.toml'" merge_suite.log ||
  fail "merge --suite of another suite: $(cat merge_suite.log)"
[ -e merged_suite/results.sqlite ] && fail "a merge refused for --suite created a store"
# ... and so is --resume of one suite's results with another suite file
run 2 resume_suite.log "$peglab" suite other_suite.toml --out whole --resume --python /bin/false
grep -q "were made from another suite file" resume_suite.log ||
  fail "--resume with another suite file: $(cat resume_suite.log)"
# an output that is one of the shards is refused before it is touched
cp -r s1 s1_copy
rm -f s1_copy/.peglab.lock
before=$(sqlite3 s1_copy/results.sqlite "SELECT value FROM meta WHERE key = 'shard'")
run 2 merge_self.log "$peglab" merge s1_copy s1_copy s2 --python /bin/false
grep -q "the output folder 's1_copy' is one of the shards" merge_self.log ||
  fail "output among the shards: $(cat merge_self.log)"
[ "$(sqlite3 s1_copy/results.sqlite "SELECT value FROM meta WHERE key = 'shard'")" = "$before" ] ||
  fail "a refused merge into one of its shards changed that shard's marks"
# a shard in a folder that cannot be written is not called damaged (as root, chmod does
# not stop writes: the check runs only for another user)
if [ "$(id -u)" != 0 ]; then
  cp -r s2 s2_ro
  rm -f s2_ro/.peglab.lock
  chmod a-w s2_ro
  run 2 merge_ro.log "$peglab" merge merged_ro s1 s2_ro --python /bin/false
  grep -q "cannot be written (read-only?)" merge_ro.log || fail "read-only shard: $(cat merge_ro.log)"
  chmod u+w s2_ro
fi

if [ "$failures" -gt 0 ]; then
  echo "$failures failure(s)"
  exit 1
fi
echo "shard tests passed"
