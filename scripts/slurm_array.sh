#!/usr/bin/env bash
# A suite as a Slurm job array: one shard per array task, then one merge.
#   sbatch --array=1-8 scripts/slurm_array.sh experiments/seed_reproduction.toml results/full
#   (when all tasks are done)  peglab merge results/full results/full.shard*
# Each task writes only its own folder (RESULTS.shardK), so no two processes share a
# store; a task that died is rerun with the same --shard and --resume. N is the array's
# size (SLURM_ARRAY_TASK_COUNT), K its index (1-based: --array=1-N).
#SBATCH --job-name=peglab-suite
#SBATCH --cpus-per-task=2
set -euo pipefail
suite="$1"
results="$2"
peglab="${PEGLAB:-build/cli/peglab}"
k="${SLURM_ARRAY_TASK_ID:?run this under sbatch --array=1-N}"
n="${SLURM_ARRAY_TASK_COUNT:?run this under sbatch --array=1-N}"
out="$results.shard$k"
resume=()
[ -e "$out/results.sqlite" ] && resume=(--resume)
exec "$peglab" suite "$suite" --shard "$k/$n" --out "$out" --jobs "${SLURM_CPUS_PER_TASK:-1}" "${resume[@]}"
