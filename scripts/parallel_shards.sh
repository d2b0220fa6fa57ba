#!/usr/bin/env bash
# A suite as N shards on one machine or over ssh hosts with GNU parallel, then one merge:
#   scripts/parallel_shards.sh experiments/seed_reproduction.toml results/full 4
#   PARALLEL_HOSTS="-S 2/node1 -S 2/node2" scripts/parallel_shards.sh ...   (over ssh)
# Each shard writes only its own folder (RESULTS.shardK), so no two processes share a
# store; rerunning the script resumes the shards that had started (--resume) and merges
# again (merging is idempotent). Debian: apt-get install parallel.
set -euo pipefail
suite="$1"
results="$2"
n="${3:-2}"
peglab="${PEGLAB:-build/cli/peglab}"
command -v parallel >/dev/null || { echo "GNU parallel is not installed (apt-get install parallel)" >&2; exit 2; }
shard() {  # k: one shard, resumed when its store exists
  local out="$results.shard$1" resume=()
  [ -e "$out/results.sqlite" ] && resume=(--resume)
  "$peglab" suite "$suite" --shard "$1/$n" --out "$out" --jobs 1 "${resume[@]}"
}
export -f shard
export peglab suite results n
# shellcheck disable=SC2086
parallel --halt now,fail=1 ${PARALLEL_HOSTS:-} shard ::: $(seq 1 "$n")
shards=()
for k in $(seq 1 "$n"); do shards+=("$results.shard$k"); done
exec "$peglab" merge "$results" "${shards[@]}"
